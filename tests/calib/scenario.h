// Calibration test scenarios: a synthetic ring rig, its perturbed initial calibration and every
// Kinect's analytic target frames (calib/synthetic_target.h). Included by the calib tests only.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "calib/calibrate.h"
#include "calib/synthetic_target.h"

namespace cylhon {
namespace test {

struct Scenario {
  SyntheticRig rig;
  Calibration initial;
  std::vector<KinectTargetFrames> frames;
};

inline Scenario MakeScenario(int positions, bool noise, uint64_t seed) {
  Scenario scenario;
  scenario.rig = MakeRingRig(3, positions, 2.5, 0.15, seed);
  scenario.initial = PerturbCalibration(scenario.rig.truth, 3.0, 0.05, seed + 1);
  SyntheticSceneOptions scene;
  scene.noise = noise;
  scene.lateral_sigma_px = 0.4;  // with noise: the Kinect's lateral noise too
  Rng rng(seed + 2);
  for (size_t k = 0; k < scenario.rig.truth.kinects.size(); ++k) {
    const KinectCalibration& kinect = scenario.rig.truth.kinects[k];
    KinectTargetFrames frames;
    frames.source = "kinect" + std::to_string(k + 1) + ".oni";
    for (const Eigen::Vector3d& centre : scenario.rig.sphere_centres_in_world) {
      frames.depth_mm.push_back(
          RenderTargetDepth(kinect.intrinsics, kinect.world_from_kinect, &centre, scene, &rng));
    }
    scenario.frames.push_back(frames);
  }
  return scenario;
}

inline double WorstRotationDeg(const std::vector<PoseDifference>& errors) {
  double worst = 0;
  for (const auto& error : errors) worst = std::max(worst, error.rotation_deg);
  return worst;
}
inline double WorstTranslationMm(const std::vector<PoseDifference>& errors) {
  double worst = 0;
  for (const auto& error : errors) worst = std::max(worst, error.translation_mm);
  return worst;
}

}  // namespace test
}  // namespace cylhon
