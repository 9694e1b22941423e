// The PCL people baseline on a real Kinect frame (PCL's own test data, data/pcl/PROVENANCE.md): PCL's
// unit test expects the 5 people of five_people.pcd with confidence above −1.5. Also reports the
// OpenCV HOG score of each person's crop (HOG-SC's scorer on real data).
#include "baselines/pcl_people.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "baselines/hog_crop.h"
#include "io/pcd.h"

namespace cylhon {
namespace {

const std::string kPclData = std::string(CYLHON_DATA_DIR) + "/pcl";

TEST(PclPeople, GroundPlaneOfALevelCameraIsItsHeightBelow) {
  // Camera 1.5 m above the floor looking along world +y (x right, y down = −z, z forward = +y).
  Eigen::Matrix3d world_from_camera_rotation;
  world_from_camera_rotation << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  const Rigid3 world_from_kinect(Eigen::Quaterniond(world_from_camera_rotation),
                                 Eigen::Vector3d(0, 0, 1.5));
  const Eigen::Vector4d ground = GroundPlaneInKinect(world_from_kinect);
  EXPECT_NEAR(ground(0), 0, 1e-12);
  EXPECT_NEAR(ground(1), 1, 1e-12);  // PCL's sign: normal down (+y), as five_people's
  EXPECT_NEAR(ground(2), 0, 1e-12);
  EXPECT_NEAR(ground(3), -1.5, 1e-12);
  // A floor point 2 m ahead (camera y = 1.5) lies on it.
  EXPECT_NEAR(ground.head<3>().dot(Eigen::Vector3d(0.3, 1.5, 2.0)) + ground(3), 0, 1e-12);
}

TEST(PclPeople, FindsTheFivePeopleOfPclsTestFrame) {
  const std::string pcd = kPclData + "/five_people.pcd";
  const std::string svm = kPclData + "/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
  ASSERT_TRUE(std::filesystem::is_regular_file(pcd)) << pcd << " (vendored in the repository)";
  ASSERT_TRUE(std::filesystem::is_regular_file(svm)) << svm << " (vendored in the repository)";
  const OrganizedCloud cloud = ReadOrganizedPcd(pcd);
  ASSERT_EQ(cloud.width, 640);
  ASSERT_EQ(cloud.height, 480);
  ASSERT_EQ(cloud.rgb.size(), cloud.size() * 3);
  Intrinsics intrinsics;
  intrinsics.fx = intrinsics.fy = 525.0;
  intrinsics.cx = 319.5;
  intrinsics.cy = 239.5;
  PclPeopleOptions options;
  options.svm_path = svm;
  const PclPeopleDetector detector(options);
  const Eigen::Vector4d ground(-0.0103586, 0.997011, 0.0765573,
                               -1.26614);  // data/pcl/PROVENANCE.md
  const auto detections = detector.Detect(cloud, intrinsics, ground);

  RgbImage image{cloud.width, cloud.height, cloud.rgb};
  int confident = 0;
  for (const PersonDetection& detection : detections) {
    // HOG-SC's crop of the same person: PCL's geometry from the detection's axis.
    const Eigen::Vector3d top = detection.top_in_camera.cast<double>();
    const Eigen::Vector3d bottom = detection.bottom_in_camera.cast<double>();
    const Eigen::Vector2d top_px = intrinsics.Project(top), bottom_px = intrinsics.Project(bottom);
    const Eigen::Vector2d centre_px = intrinsics.Project(0.5 * (top + bottom));
    CropBox box;
    box.visible = true;
    box.pixel_height = bottom_px.y() - top_px.y();
    box.height = int(std::floor(box.pixel_height / 0.75 + 0.5));
    box.width = int(std::floor(box.pixel_height * 64 / (0.75 * 128) + 0.5));
    box.x_min = int(std::floor(centre_px.x() - box.width / 2 + 0.5));
    box.y_min = int(std::floor(centre_px.y() - box.height / 2 + 0.5));
    const double hog = HogCandidateScore(image, box);
    std::printf(
        "five_people: person at (%.2f, %.2f, %.2f) m, height %.2f m, %d points: PCL confidence "
        "%.3f, OpenCV HOG score %.3f (box %dx%d at %d,%d)\n",
        detection.centroid_in_camera.x(), detection.centroid_in_camera.y(),
        detection.centroid_in_camera.z(), detection.height_m, detection.points,
        detection.confidence, hog, box.width, box.height, box.x_min, box.y_min);
    EXPECT_TRUE(std::isfinite(hog));
    confident += detection.confidence > -1.5;
  }
  EXPECT_EQ(confident, 5) << detections.size() << " clusters";
}

TEST(PclPeople, DefaultSvmIsTheVendoredCopy) {
  EXPECT_EQ(PclPeopleOptions().svm_path, kPclData + "/trainedLinearSVMForPeopleDetectionWithHOG.yaml");
  EXPECT_TRUE(std::filesystem::is_regular_file(DefaultPclSvmPath())) << DefaultPclSvmPath();
}

TEST(PclPeople, MissingSvmIsAUserError) {
  PclPeopleOptions options;
  options.svm_path = "/nonexistent/svm.yaml";
  EXPECT_THROW(PclPeopleDetector detector(options), std::runtime_error);
}

TEST(PclPeople, CloudFromDepthBackProjectsAndMarksHoles) {
  Intrinsics intrinsics;
  intrinsics.width = 4;
  intrinsics.height = 2;
  intrinsics.cx = 1.5;
  intrinsics.cy = 0.5;
  std::vector<uint16_t> depth(8, 2000);
  depth[3] = 0;
  const OrganizedCloud cloud = CloudFromDepth(depth, {}, intrinsics);
  ASSERT_EQ(cloud.points_in_camera.size(), 8u);
  EXPECT_TRUE(std::isnan(cloud.points_in_camera[3].z()));
  EXPECT_NEAR(cloud.points_in_camera[0].z(), 2.0, 1e-6);
  const Eigen::Vector2d pixel = intrinsics.Project(cloud.points_in_camera[6].cast<double>());
  EXPECT_NEAR(pixel.x(), 2.0, 1e-6);
  EXPECT_NEAR(pixel.y(), 1.0, 1e-6);
  EXPECT_THROW(CloudFromDepth(std::vector<uint16_t>(3, 0), {}, intrinsics), std::runtime_error);
}

}  // namespace
}  // namespace cylhon
