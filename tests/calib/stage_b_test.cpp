#include "calib/stage_b.h"

#include <gtest/gtest.h>

#include "calib/synthetic_target.h"
#include "core/config.h"

namespace cylhon {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Two Kinects looking into a corner of a 4 m × 4 m room from about 3.5 m: the floor and both walls
// around the corner are in both views, which fixes all six degrees of freedom of their relative
// pose.
struct CornerScene {
  std::vector<Rigid3> truth;
  std::vector<Intrinsics> intrinsics;
  std::vector<SceneCapture> captures;
};

CornerScene MakeCornerScene(bool noise, int captures, uint64_t seed) {
  CornerScene scene;
  scene.truth = {LookAtPose({0.6, 0.1, 1.6}, {-2.0, -2.0, 0.6}),
                 LookAtPose({0.1, 0.6, 1.5}, {-2.0, -2.0, 0.7})};
  scene.intrinsics.assign(2, Intrinsics());
  SyntheticSceneOptions room;
  room.room_half_size_m = 2.0;
  room.noise = noise;
  room.lateral_sigma_px = 0.4;
  Rng rng(seed);
  for (int c = 0; c < captures; ++c) {
    SceneCapture capture;
    capture.source = "capture" + std::to_string(c);
    for (size_t k = 0; k < scene.truth.size(); ++k) {
      capture.depth_mm.push_back(
          RenderTargetDepth(scene.intrinsics[k], scene.truth[k], nullptr, room, &rng));
    }
    scene.captures.push_back(capture);
  }
  return scene;
}

CalibrateOptions StageBOptions(bool noise) {
  CalibrateOptions options;
  options.stage_b = true;
  options.stage_b_rounds = 20;
  options.stage_b_max_distance_m = 0.1;  // the test's perturbation is larger than stage A leaves
  options.lateral_noise_px = noise ? 0.4 : 0.0;
  return options;
}

// kinect1_from_kinect2 of `poses` vs the truth.
PoseDifference RelativeError(const std::vector<Rigid3>& poses, const std::vector<Rigid3>& truth) {
  const Rigid3 estimate = poses[0].Inverse() * poses[1];
  const Rigid3 expected = truth[0].Inverse() * truth[1];
  return {RotationDifferenceDeg(estimate, expected),
          (estimate.translation - expected.translation).norm() * 1e3};
}

TEST(StageB, RecoversAPerturbedKinectFromTheSceneAlone) {
  for (bool noise : {false, true}) {
    for (uint64_t seed : {1u, 2u}) {
      const CornerScene scene = MakeCornerScene(noise, noise ? 2 : 1, seed);
      Rng rng(seed + 10);
      std::normal_distribution<double> normal(0.0, 1.0);
      const Eigen::Vector3d axis =
          Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      const Eigen::Vector3d shift =
          0.02 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      std::vector<Rigid3> poses = scene.truth;
      const Rigid3 delta = Rigid3::FromAxisAngle(axis, 0.5 * kPi / 180.0);
      poses[1] = Rigid3(delta.rotation * poses[1].rotation, poses[1].translation + shift);
      const PoseDifference before = RelativeError(poses, scene.truth);
      std::vector<Eigen::Vector3d> no_centres;
      const StageBReport report = RefineOnScene(scene.captures, scene.intrinsics,
                                                StageBOptions(noise), {}, &no_centres, &poses);
      const PoseDifference after = RelativeError(poses, scene.truth);
      EXPECT_GT(before.rotation_deg, 0.4);
      EXPECT_LT(after.rotation_deg, noise ? 0.02 : 0.005) << "noise " << noise << " seed " << seed;
      EXPECT_LT(after.translation_mm, noise ? 1.0 : 0.2) << "noise " << noise << " seed " << seed;
      EXPECT_GT(report.matches, 500);
      EXPECT_LT(report.rms_after_mm, report.rms_before_mm);
      // The gauge: Kinect 1 does not move.
      EXPECT_LT(RotationDifferenceDeg(poses[0], scene.truth[0]), 1e-9);
      EXPECT_LT((poses[0].translation - scene.truth[0].translation).norm(), 1e-9);
      std::printf("noise %d seed %d: %.3f deg %.2f mm -> %.4f deg %.3f mm, %d matches, %d rounds\n",
                  noise, static_cast<int>(seed), before.rotation_deg, before.translation_mm,
                  after.rotation_deg, after.translation_mm, report.matches, report.rounds);
    }
  }
}

TEST(StageB, KeepsTrueKinectPoses) {
  const CornerScene scene = MakeCornerScene(false, 1, 4);
  std::vector<Rigid3> poses = scene.truth;
  std::vector<Eigen::Vector3d> no_centres;
  RefineOnScene(scene.captures, scene.intrinsics, StageBOptions(false), {}, &no_centres, &poses);
  const PoseDifference after = RelativeError(poses, scene.truth);
  EXPECT_LT(after.rotation_deg, 0.005);
  EXPECT_LT(after.translation_mm, 0.2);
}

TEST(StageB, BadInputNamesTheCapture) {
  CornerScene scene = MakeCornerScene(false, 1, 5);
  std::vector<Rigid3> poses = scene.truth;
  std::vector<Eigen::Vector3d> no_centres;
  auto message = [&](const std::vector<SceneCapture>& captures, const std::vector<Rigid3>& start) {
    std::vector<Rigid3> refined = start;
    try {
      RefineOnScene(captures, scene.intrinsics, StageBOptions(false), {}, &no_centres, &refined);
    } catch (const Error& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(message({}, poses).find("stage_b"), std::string::npos);
  std::vector<SceneCapture> one_kinect = scene.captures;
  one_kinect[0].depth_mm.pop_back();
  EXPECT_NE(message(one_kinect, poses).find("capture0"), std::string::npos);
  std::vector<SceneCapture> wrong_size = scene.captures;
  wrong_size[0].depth_mm[1].resize(100);
  EXPECT_NE(message(wrong_size, poses).find("kinect2"), std::string::npos);
  // Kinect 2 turned away: nothing is seen by both.
  std::vector<Rigid3> apart = poses;
  apart[1] = Rigid3(
      Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ())) * apart[1].rotation,
      apart[1].translation);
  EXPECT_NE(message(scene.captures, apart).find("no surface two Kinects both see"),
            std::string::npos);
}

}  // namespace
}  // namespace cylhon
