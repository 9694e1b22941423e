#include "io/calibration_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "core/rng.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

Calibration ThreeKinects() {
  Calibration calibration;
  for (int i = 0; i < 3; ++i) {
    KinectCalibration kinect;
    kinect.intrinsics.fx = 580 + i;
    kinect.intrinsics.fy = 581 + i;
    kinect.intrinsics.cx = 320.25;
    kinect.intrinsics.cy = 240.5;
    kinect.world_from_kinect = Rigid3::FromAxisAngle(Eigen::Vector3d(0.3, 0.1 * i, 1), 2.0944 * i,
                                                     Eigen::Vector3d(2.5 * i, -1.0, 2.0));
    calibration.kinects.push_back(kinect);
  }
  calibration.provenance = "test";
  return calibration;
}

TEST(CalibrationFile, RoundTripKeepsEveryKinect) {
  testing::TempDir dir("calib_roundtrip");
  const std::string path = dir.File("calibration.yml");
  const Calibration written = ThreeKinects();
  WriteCalibration(path, written);
  const Calibration read = ReadCalibration(path);
  ASSERT_EQ(read.kinects.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_LT((read.kinects[i].intrinsics.K() - written.kinects[i].intrinsics.K()).norm(), 1e-12);
    EXPECT_LT((read.kinects[i].world_from_kinect.ToMatrix() - written.kinects[i].world_from_kinect.ToMatrix())
                  .norm(),
              1e-12);
    EXPECT_EQ(read.kinects[i].intrinsics.width, 640);
  }
  EXPECT_EQ(read.provenance, "test");
  EXPECT_NO_THROW(CheckKinectCount(read, 3, path));
}

}  // namespace
}  // namespace cylhon
