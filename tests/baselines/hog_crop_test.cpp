// HOG-SC's crop geometry (PCL PersonClassifier's box) on a synthetic projection, replication
// padding, and the OpenCV people detector's score.
#include "baselines/hog_crop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cylhon {
namespace {

// A Kinect 3 m from the origin along −y, at height h, looking along +y (level): x right, y down.
KinectCalibration LevelKinect(double height_m) {
  Eigen::Matrix3d world_from_camera_rotation;
  world_from_camera_rotation << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  KinectCalibration kinect;
  kinect.world_from_kinect =
      Rigid3(Eigen::Quaterniond(world_from_camera_rotation), Eigen::Vector3d(0, -3.0, height_m));
  return kinect;
}

std::vector<Eigen::Vector3f> Column(double x, double y, double top_m, int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> lateral(-0.2, 0.2), up(0.0, top_m);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < count; ++i) points.emplace_back(x + lateral(rng), y + lateral(rng), up(rng));
  points.emplace_back(x, y, top_m);  // the top
  return points;
}

TEST(HogCrop, BoxFollowsPclGeometryOnRandomPeople) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> place(-0.8, 0.8), height(1.4, 2.0), camera(1.0, 2.2);
  for (int trial = 0; trial < 50; ++trial) {
    const KinectCalibration kinect = LevelKinect(camera(rng));
    const double x = place(rng), y = place(rng), top = height(rng);
    const auto points = Column(x, y, top, 400, trial);
    const CropBox box = PersonCropBox(points, kinect);
    // Expected: the axis from the floor below the centroid to the top, projected (eq. 2).
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& p : points) centroid += p.cast<double>();
    centroid /= double(points.size());
    const Rigid3 kinect_from_world = kinect.world_from_kinect.Inverse();
    const Eigen::Vector3d bottom_c =
        kinect_from_world * Eigen::Vector3d(centroid.x(), centroid.y(), 0);
    const Eigen::Vector3d top_c =
        kinect_from_world * Eigen::Vector3d(centroid.x(), centroid.y(), top);
    const double pixel_height =
        kinect.intrinsics.Project(bottom_c).y() - kinect.intrinsics.Project(top_c).y();
    // Level camera: the axis' projected length is f · height / depth.
    EXPECT_NEAR(pixel_height, kinect.intrinsics.fy * top / bottom_c.z(), 1e-6);
    EXPECT_NEAR(box.pixel_height, pixel_height, 1e-3);  // float clouds
    EXPECT_NEAR(box.height, pixel_height / 0.75, 0.5 + 1e-3);
    EXPECT_NEAR(box.width, pixel_height / 1.5, 0.5 + 1e-3);
    const Eigen::Vector2d centre = kinect.intrinsics.Project(0.5 * (bottom_c + top_c));
    EXPECT_NEAR(box.x_min + box.width / 2.0, centre.x(), 1.0);
    EXPECT_NEAR(box.y_min + box.height / 2.0, centre.y(), 1.0);
    EXPECT_TRUE(box.visible);
  }
}

TEST(HogCrop, CandidateBehindTheKinectIsNotVisible) {
  const KinectCalibration kinect = LevelKinect(1.5);
  const auto points = Column(0, -5.0, 1.7, 200, 1);  // 2 m behind the camera
  const CropBox box = PersonCropBox(points, kinect);
  EXPECT_FALSE(box.visible);
  EXPECT_EQ(box.visible_points, 0);
  RgbImage image{640, 480, std::vector<uint8_t>(640 * 480 * 3, 100)};
  EXPECT_TRUE(std::isnan(HogCandidateScore(image, box)));
  // Visibility can come from another cloud (the part this Kinect saw): too few points.
  const std::vector<Eigen::Vector3f> seen(5, Eigen::Vector3f(0, 0, 1));
  EXPECT_FALSE(PersonCropBox(Column(0, 0, 1.7, 200, 2), kinect, HogCropOptions(), &seen).visible);
}

TEST(HogCrop, CropOutsideTheImageReplicatesTheBorder) {
  RgbImage image{8, 6, std::vector<uint8_t>(8 * 6 * 3)};
  for (int v = 0; v < 6; ++v)
    for (int u = 0; u < 8; ++u)
      for (int c = 0; c < 3; ++c) image.rgb[(v * 8 + u) * 3 + c] = uint8_t(10 * u + c);
  CropBox box;
  box.visible = true;
  box.x_min = -4;  // 4 px left of the image, 4 px inside
  box.y_min = -2;
  box.width = 8;
  box.height = 10;
  const RgbImage crop = CropWithReplication(image, box, 8, 10);  // no resampling
  ASSERT_EQ(crop.rgb.size(), 8u * 10 * 3);
  for (int v = 0; v < 10; ++v) {
    for (int u = 0; u < 8; ++u) {
      const int source_u = std::max(0, u - 4);
      EXPECT_EQ(crop.rgb[(v * 8 + u) * 3 + 1], 10 * source_u + 1) << u << "," << v;
    }
  }
}

TEST(HogCrop, FlatWindowScoresBelowZeroAndScoreIsFinite) {
  // A uniform window has no gradients: the score is ρ alone, the detector's bias (negative).
  const RgbImage flat{64, 128, std::vector<uint8_t>(64 * 128 * 3, 128)};
  const double score = HogPeopleScore(flat);
  EXPECT_TRUE(std::isfinite(score));
  EXPECT_LT(score, 0.0);
  std::mt19937_64 rng(3);
  RgbImage noise{64, 128, std::vector<uint8_t>(64 * 128 * 3)};
  for (auto& byte : noise.rgb) byte = uint8_t(rng() & 255);
  EXPECT_TRUE(std::isfinite(HogPeopleScore(noise)));
}

}  // namespace
}  // namespace cylhon
