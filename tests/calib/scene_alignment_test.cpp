#include "calib/scene_alignment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "calib/synthetic_target.h"

namespace cylhon {
namespace {

// Two Kinects looking into the corner (−2, −2) of a 4 m × 4 m room from about 3.5 m: both see the
// floor and the two walls around the corner.
std::vector<Rigid3> CornerRig() {
  return {LookAtPose({0.6, 0.1, 1.6}, {-2.0, -2.0, 0.6}),
          LookAtPose({0.1, 0.6, 1.5}, {-2.0, -2.0, 0.7})};
}

SyntheticSceneOptions CornerRoom(bool noise) {
  SyntheticSceneOptions scene;
  scene.walls = true;
  scene.room_half_size_m = 2.0;
  scene.noise = noise;
  scene.lateral_sigma_px = 0.4;
  return scene;
}

// The sensor model of the fit matches the data: noise-free data has only the 1 mm depth rounding.
SceneAlignmentOptions Alignment(bool noise) {
  SceneAlignmentOptions options;
  options.lateral_noise_px = noise ? 0.4 : 0.0;
  options.depth_noise_coeff = noise ? 1.425e-3 : 1e-5;
  return options;
}

TEST(ScenePlanes, NoiseFreePlanesLieOnTheRoomAndFaceTheKinect) {
  const Intrinsics intrinsics;
  const Rigid3 world_from_kinect = CornerRig().front();
  Rng rng(1);
  const std::vector<uint16_t> depth =
      RenderTargetDepth(intrinsics, world_from_kinect, nullptr, CornerRoom(false), &rng);
  const ScenePlanes planes = FitScenePlanes(depth, intrinsics, Alignment(false));
  ASSERT_GT(planes.ValidCount(), 1000);
  for (size_t block = 0; block < planes.valid.size(); ++block) {
    if (!planes.valid[block]) continue;
    const Eigen::Vector3d point = world_from_kinect * planes.centroids_in_kinect[block];
    const Eigen::Vector3d normal = world_from_kinect.rotation * planes.normals_in_kinect[block];
    // On the floor z = 0 or a wall x = −2 / y = −2 (within the 1 mm depth rounding), normal along
    // it.
    const double distance =
        std::min({std::abs(point.z()), std::abs(point.x() + 2.0), std::abs(point.y() + 2.0)});
    EXPECT_LT(distance, 1.5e-3) << point.transpose();
    EXPECT_GT(normal.cwiseAbs().maxCoeff(), std::cos(2.0 * 3.14159265 / 180)) << normal.transpose();
    EXPECT_LT(planes.normals_in_kinect[block].dot(planes.centroids_in_kinect[block]),
              0);  // towards the Kinect
  }
}

TEST(ScenePlanes, DistanceUncertaintyMatchesTheErrorsUnderKinectNoise) {
  // Under noise, the planes' distances to the true surfaces divided by their predicted sigma have
  // an rms of about 1 and no bias: the inverse-depth fit is unbiased and its covariance honest.
  const Intrinsics intrinsics;
  double sum = 0, sum_sq = 0;
  int count = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    for (const Rigid3& world_from_kinect : CornerRig()) {
      Rng rng(seed);
      const std::vector<uint16_t> depth =
          RenderTargetDepth(intrinsics, world_from_kinect, nullptr, CornerRoom(true), &rng);
      const ScenePlanes planes = FitScenePlanes(depth, intrinsics, Alignment(true));
      for (size_t block = 0; block < planes.valid.size(); ++block) {
        if (!planes.valid[block]) continue;
        const Eigen::Vector3d point = world_from_kinect * planes.centroids_in_kinect[block];
        const Eigen::Vector3d normal = world_from_kinect.rotation * planes.normals_in_kinect[block];
        double signed_distance = 0;  // of the estimate from the true plane, along its normal
        if (std::abs(normal.z()) > 0.9)
          signed_distance = point.z() * (normal.z() > 0 ? 1 : -1);
        else if (std::abs(normal.x()) > 0.9)
          signed_distance = (point.x() + 2.0) * (normal.x() > 0 ? 1 : -1);
        else if (std::abs(normal.y()) > 0.9)
          signed_distance = (point.y() + 2.0) * (normal.y() > 0 ? 1 : -1);
        else
          continue;
        sum += signed_distance / planes.sigmas_m[block];
        sum_sq += std::pow(signed_distance / planes.sigmas_m[block], 2);
        ++count;
      }
    }
  }
  ASSERT_GT(count, 1000);
  std::printf("%d planes: mean distance / sigma %.3f, rms %.3f\n", count, sum / count,
              std::sqrt(sum_sq / count));
  EXPECT_NEAR(sum / count, 0.0, 0.15);
  EXPECT_NEAR(std::sqrt(sum_sq / count), 1.0, 0.3);
}

TEST(MatchScene, TruePosesGiveMatchesOnTheSharedSurfacesWithZeroDistance) {
  const Intrinsics intrinsics;
  const std::vector<Rigid3> truth = CornerRig();
  std::vector<ScenePlanes> views;
  for (const Rigid3& pose : truth) {
    Rng rng(3);
    views.push_back(
        FitScenePlanes(RenderTargetDepth(intrinsics, pose, nullptr, CornerRoom(false), &rng),
                       intrinsics, Alignment(false)));
  }
  const std::vector<SceneMatch> matches =
      MatchScene(views, {intrinsics, intrinsics}, truth, Alignment(false));
  ASSERT_GT(matches.size(), 500u);
  int forward = 0;
  for (const SceneMatch& match : matches) {
    EXPECT_NE(match.kinect_i, match.kinect_j);
    EXPECT_LT(std::abs(MatchDistance(match, truth)), 2e-3);
    EXPECT_GT(match.sigma_m, 0);
    forward += match.kinect_i == 0 ? 1 : 0;
  }
  // Both directions are matched.
  EXPECT_GT(forward, 0);
  EXPECT_LT(forward, static_cast<int>(matches.size()));
}

TEST(SceneAlignmentOptions, CheckNamesTheField) {
  SceneAlignmentOptions options;
  EXPECT_EQ(options.Check(), "");
  options.block_px = 1;
  EXPECT_NE(options.Check().find("block_px"), std::string::npos);
  options = SceneAlignmentOptions();
  options.max_normal_angle_deg = 95;
  EXPECT_NE(options.Check().find("max_normal_angle_deg"), std::string::npos);
}

}  // namespace
}  // namespace cylhon
