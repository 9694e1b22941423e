// The detection preview (detect/preview.h) on an analytic scene: the sheet's size follows its
// layout; the cylinder is drawn where it projects (and nothing where there is no detection); a
// Kinect without RGB shows its depth in grey; the top view's arrow follows facing_deg (90° points
// up the image, world +y); RecordingImages reads an ONI's colour and treats an all-black PCD as
// none.
#include "detect/preview.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "cpc/synthetic_scene.h"
#include "io/oni.h"
#include "io/pcd.h"
#include "io/recording.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

constexpr int kTop = 480;                    // PreviewOptions::top_view_px
const cv::Vec3b kPlainBgr(150, 120, 90);     // Kinect 1's uniform RGB (90, 120, 150)
const Eigen::Vector2d kPersonXy(0.3, -0.2);  // where the scene's person stands

struct Frame {
  // Far enough that the whole 2 m cylinder is in view.
  Calibration calibration = RingOfKinects(2, 4.5, 1.5, Eigen::Vector3d(0, 0, 0.9));
  std::vector<OrganizedView> views;
  std::vector<KinectImage> images;  // Kinect 1: uniform colour; Kinect 2: none
  std::vector<Eigen::Vector3f> points_in_world;

  Frame() {
    SyntheticScene scene = SyntheticScene::Room(6.0);
    SyntheticScene::Cylinder person;
    person.center_xy = kPersonXy;
    scene.cylinders.push_back(person);
    for (const KinectCalibration& kinect : calibration.kinects) {
      views.push_back(BackProjectDepth(RenderDepth(scene, kinect), kinect.intrinsics));
      for (const Eigen::Vector3f& point : views.back().points_in_camera) {
        if (!point.allFinite()) continue;
        const Eigen::Vector3d in_world = kinect.world_from_kinect * point.cast<double>();
        if (in_world.z() > 0.05 && in_world.head<2>().cwiseAbs().maxCoeff() < 5.9) {
          points_in_world.push_back(in_world.cast<float>());
        }
      }
    }
    KinectImage plain;
    plain.width = 640;
    plain.height = 480;
    for (int i = 0; i < 640 * 480; ++i) plain.rgb.insert(plain.rgb.end(), {90, 120, 150});
    images = {plain, KinectImage()};
  }

  cv::Mat Render(const std::vector<Detection>& detections) const {
    const std::string png = RenderDetectionPreview(views, images, points_in_world, detections,
                                                   calibration, PreviewOptions(), "test/0");
    return cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_COLOR);
  }
};

Detection PersonDetection(double facing_deg) {
  Detection detection;
  detection.x_m = kPersonXy.x();
  detection.y_m = kPersonXy.y();
  detection.score = 0.9;
  detection.facing_deg = facing_deg;
  return detection;
}

bool DiffersNear(const cv::Mat& image, cv::Point at, const cv::Vec3b& plain) {
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      if (image.at<cv::Vec3b>(at + cv::Point(du, dv)) != plain) return true;
    }
  }
  return false;
}

TEST(DetectionPreview, DrawsTheCylinderWhereItProjectsAndNothingElse) {
  const Frame frame;
  const cv::Mat plain = frame.Render({});
  const cv::Mat drawn = frame.Render({PersonDetection(0)});
  ASSERT_EQ(drawn.cols, 640 * 2 + kTop);
  ASSERT_EQ(drawn.rows, 480);
  ASSERT_EQ(plain.size(), drawn.size());

  // No detection: Kinect 1's tile is its RGB, untouched below the label.
  for (int v = 30; v < 480; v += 7) {
    for (int u = 0; u < 640; u += 7)
      ASSERT_EQ(plain.at<cv::Vec3b>(v, u), kPlainBgr) << u << "," << v;
  }
  // The bottom and top circles' projections in Kinect 1 carry the drawing.
  const KinectCalibration& kinect = frame.calibration.kinects[0];
  const Rigid3 kinect_from_world = kinect.world_from_kinect.Inverse();
  int inside = 0, marked = 0;
  for (double z : {0.0, 2.0}) {
    for (int i = 0; i < 48; ++i) {
      const double angle = 2 * M_PI * i / 48;
      const Eigen::Vector3d on_circle(kPersonXy.x() + 0.5 * std::cos(angle),
                                      kPersonXy.y() + 0.5 * std::sin(angle), z);
      const Eigen::Vector2d pixel = kinect.intrinsics.Project(kinect_from_world * on_circle);
      const cv::Point at(cvRound(pixel.x()), cvRound(pixel.y()));
      if (at.x < 1 || at.y < 30 || at.x >= 639 || at.y >= 479) continue;
      ++inside;
      marked += DiffersNear(drawn, at, kPlainBgr);
    }
  }
  EXPECT_GE(inside, 90);  // (nearly) all of both circles is in view
  EXPECT_EQ(marked, inside);
  // Far from the cylinder (the image's bottom corners) nothing is drawn.
  EXPECT_EQ(drawn.at<cv::Vec3b>(475, 5), kPlainBgr);
  EXPECT_EQ(drawn.at<cv::Vec3b>(475, 634), kPlainBgr);
}

TEST(DetectionPreview, AKinectWithoutRgbShowsItsDepthInGrey) {
  const Frame frame;
  const cv::Mat plain = frame.Render({});
  int grey = 0, black = 0;
  const OrganizedView& view = frame.views[1];
  for (int v = 30; v < 480; v += 9) {
    for (int u = 0; u < 640; u += 9) {
      const cv::Vec3b pixel = plain.at<cv::Vec3b>(v, 640 + u);
      EXPECT_TRUE(pixel[0] == pixel[1] && pixel[1] == pixel[2]) << u << "," << v;
      // Depth: grey (light near); none (the far wall is beyond the 8 m render): black.
      const bool has_depth = view.points_in_camera[size_t(v) * 640 + u].allFinite();
      EXPECT_EQ(pixel[0] > 0, has_depth) << u << "," << v;
      grey += has_depth;
      black += !has_depth;
    }
  }
  EXPECT_GT(grey, 1000);
  EXPECT_GT(black, 100);
}

// The mean image row of the top-view pixels where render `a` has a colour (the detection's: the
// grid, the points and the Kinects are grey) and render `b` has not the same.
double MeanRowOfChange(const cv::Mat& a, const cv::Mat& b) {
  double rows = 0;
  int count = 0;
  for (int v = 0; v < kTop; ++v) {
    for (int u = 1280; u < 1280 + kTop; ++u) {
      const cv::Vec3b pixel = a.at<cv::Vec3b>(v, u);
      const bool coloured = pixel[0] != pixel[1] || pixel[1] != pixel[2];
      if (coloured && pixel != b.at<cv::Vec3b>(v, u)) {
        rows += v;
        ++count;
      }
    }
  }
  EXPECT_GT(count, 20);
  return rows / std::max(1, count);
}

TEST(DetectionPreview, TheTopViewArrowFollowsFacing) {
  const Frame frame;
  const cv::Mat plain = frame.Render({});
  const cv::Mat up = frame.Render({PersonDetection(90)});     // world +y
  const cv::Mat down = frame.Render({PersonDetection(270)});  // world -y
  const cv::Mat east = frame.Render({PersonDetection(0)});
  // +y is up the image (lower rows), -y down.
  EXPECT_LT(MeanRowOfChange(up, down), MeanRowOfChange(down, up) - 10);
  EXPECT_LT(MeanRowOfChange(up, plain), MeanRowOfChange(down, plain));
  // The footprint alone is drawn in all three: the top view changed from the plain one.
  EXPECT_GT(MeanRowOfChange(east, plain), 0);
}

TEST(RecordingImages, ReadsOniColourAndTakesABlackPcdForNone) {
  testing::TempDir dir("preview_images");
  const std::string oni_recording = dir.File("oni");
  RecordingInfo info;
  info.kinect_count = 1;
  info.width = 64;
  info.height = 48;
  info.sessions = {"s0"};
  info.has_calibration_target = false;
  std::filesystem::create_directories(oni_recording + "/sessions/s0");
  WriteRecordingInfo(oni_recording, info);
  OniStreamInfo stream;
  stream.width = 64;
  stream.height = 48;
  std::vector<OniFrame> frames(3);
  for (int f = 0; f < 3; ++f) {
    frames[f].depth_mm.assign(64 * 48, 1500);
    frames[f].rgb.assign(64 * 48 * 3, static_cast<uint8_t>(60 + 60 * f));
    frames[f].timestamp_us = 33333u * f;
  }
  WriteOni(SessionOniPath(oni_recording, "s0", 1), stream, frames);
  RecordingImages oni(oni_recording, 2);
  for (int f : {0, 1, 2, 1}) {  // a cache hit, a re-read past it, one before it
    const std::vector<KinectImage> images = oni.Read("s0", f);
    ASSERT_EQ(images.size(), 1u);
    ASSERT_EQ(images[0].rgb.size(), 64u * 48 * 3);
    EXPECT_NEAR(images[0].rgb[64 * 24 * 3 + 96], 60 + 60 * f, 6) << f;  // JPEG: near
  }
  EXPECT_THROW(oni.Read("s0", 3), Error);

  const std::string pcd_recording = dir.File("pcd");
  info.has_oni = false;
  info.has_pcd = true;
  std::filesystem::create_directories(pcd_recording + "/sessions/s0");
  WriteRecordingInfo(pcd_recording, info);
  OrganizedCloud cloud;
  cloud.width = 64;
  cloud.height = 48;
  cloud.points_in_camera.assign(64 * 48, Eigen::Vector3f(0, 0, 1.5f));
  WriteOrganizedPcd(SessionPcdPath(pcd_recording, "s0", 1, 0), cloud);  // no colour: rgb 0
  cloud.rgb.assign(64 * 48 * 3, 200);
  WriteOrganizedPcd(SessionPcdPath(pcd_recording, "s0", 1, 1), cloud);
  RecordingImages pcd(pcd_recording, 2);
  EXPECT_TRUE(pcd.Read("s0", 0)[0].rgb.empty());
  EXPECT_EQ(pcd.Read("s0", 1)[0].rgb, cloud.rgb);
}

}  // namespace
}  // namespace cylhon
