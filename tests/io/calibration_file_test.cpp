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
  CheckKinectCount(read, 3, path);
  EXPECT_THROW(CheckKinectCount(read, 2, path), Error);
}

std::string ReadError(const std::string& path) {
  try {
    ReadCalibration(path);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(CalibrationFile, BadFilesNameTheFileAndNode) {
  testing::TempDir dir("calib_bad");
  EXPECT_NE(ReadError(dir.File("missing.yml")).find("missing.yml"), std::string::npos);
  const std::string no_kinect = dir.File("none.yml");
  std::ofstream(no_kinect) << "%YAML:1.0\n---\nother: 1\n";
  EXPECT_NE(ReadError(no_kinect).find("kinect1"), std::string::npos);
  const std::string no_pose = dir.File("nopose.yml");
  std::ofstream(no_pose) << "%YAML:1.0\n---\nkinect1:\n  K: !!opencv-matrix\n    rows: 3\n    cols: 3\n"
                            "    dt: d\n    data: [580, 0, 320, 0, 580, 240, 0, 0, 1]\n  width: 640\n"
                            "  height: 480\n";
  const std::string message = ReadError(no_pose);
  EXPECT_NE(message.find("kinect1.world_from_kinect"), std::string::npos) << message;
  const std::string skewed = dir.File("skewed.yml");
  std::ofstream(skewed) << "%YAML:1.0\n---\nkinect1:\n  K: !!opencv-matrix\n    rows: 3\n    cols: 3\n"
                           "    dt: d\n    data: [580, 0, 320, 0, 580, 240, 0, 0, 1]\n  width: 640\n"
                           "  height: 480\n  world_from_kinect: !!opencv-matrix\n    rows: 4\n    cols: 4\n"
                           "    dt: d\n    data: [1, 0.2, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
  EXPECT_NE(ReadError(skewed).find("not a rotation"), std::string::npos) << ReadError(skewed);
}

}  // namespace
}  // namespace cylhon
