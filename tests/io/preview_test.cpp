// The contact sheet of a recording: a small recording made here (our ONI writer, a calibration, one
// session) gives a PNG with a depth and an RGB tile per Kinect and a top view with points in it.
#include "io/preview.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/calibration_file.h"
#include "io/oni.h"
#include "io/recording.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

TEST(Preview, WritesASheetWithEveryKinectAndATopView) {
  testing::TempDir dir("preview");
  const std::string recording = dir.path().string();
  RecordingInfo info;
  info.kinect_count = 2;
  info.width = 64;
  info.height = 48;
  info.sessions = {"s0000"};
  info.has_calibration_target = false;
  WriteRecordingInfo(recording, info);
  Calibration calibration;
  for (int kinect = 0; kinect < 2; ++kinect) {
    KinectCalibration one;
    one.intrinsics = {58, 58, 31.5, 23.5, 64, 48};
    // Looking horizontally along world +x / -x from 1 m high: camera z forward, y down.
    Eigen::Matrix3d world_from_camera;
    world_from_camera << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    if (kinect == 1) world_from_camera = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()) * world_from_camera;
    one.world_from_kinect = Rigid3(Eigen::Quaterniond(world_from_camera),
                                   Eigen::Vector3d(kinect == 0 ? -2 : 2, 0, 1));
    calibration.kinects.push_back(one);
  }
  WriteCalibration(recording + "/calibration_initial.yml", calibration);
  OniStreamInfo stream;
  stream.width = 64;
  stream.height = 48;
  OniFrame frame;
  frame.depth_mm.assign(64 * 48, 2000);  // a wall 2 m ahead: at the world origin's x
  frame.rgb.assign(64 * 48 * 3, 128);
  for (int kinect = 1; kinect <= 2; ++kinect) WriteOni(SessionOniPath(recording, "s0000", kinect), stream, {frame});

  const std::string png = dir.File("sheet.png");
  WriteRecordingPreview(recording, "", 0, png);
  const cv::Mat sheet = cv::imread(png);
  ASSERT_FALSE(sheet.empty());
  EXPECT_GT(sheet.cols, 2 * 320);  // two Kinect columns and the top view
  // The top view (right of the Kinect columns) has points: the two walls at x = 0 above the floor.
  const cv::Mat top = sheet(cv::Rect(2 * 320, 30, sheet.cols - 2 * 320, sheet.rows - 30));
  int points = 0;  // pixels of the points' colour (green channel 80), not the white Kinect marks
  for (int y = 0; y < top.rows; ++y) {
    for (int x = 0; x < top.cols; ++x) {
      const cv::Vec3b pixel = top.at<cv::Vec3b>(y, x);
      points += pixel[1] == 80 && pixel[0] + pixel[2] > 200;
    }
  }
  EXPECT_GT(points, 20);

  EXPECT_THROW(WriteRecordingPreview(recording, "s0009", 0, dir.File("x.png")), Error);
  EXPECT_THROW(WriteRecordingPreview(recording, "", 5, dir.File("y.png")), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.File("y.png")));
}

}  // namespace
}  // namespace cylhon
