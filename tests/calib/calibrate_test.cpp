#include "calib/calibrate.h"

#include <gtest/gtest.h>

#include "calib/synthetic_target.h"
#include "core/config.h"

namespace cylhon {
namespace {

struct Scenario {
  SyntheticRig rig;
  Calibration initial;
  std::vector<KinectTargetFrames> frames;
};

Scenario MakeScenario(int positions, bool noise, uint64_t seed) {
  Scenario scenario;
  scenario.rig = MakeRingRig(3, positions, 2.5, 0.15, seed);
  scenario.initial = PerturbCalibration(scenario.rig.truth, 3.0, 0.05, seed + 1);
  SyntheticSceneOptions scene;
  scene.noise = noise;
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

double WorstRotationDeg(const std::vector<PoseDifference>& errors) {
  double worst = 0;
  for (const auto& error : errors) worst = std::max(worst, error.rotation_deg);
  return worst;
}
double WorstTranslationMm(const std::vector<PoseDifference>& errors) {
  double worst = 0;
  for (const auto& error : errors) worst = std::max(worst, error.translation_mm);
  return worst;
}

TEST(Calibrate, NoiseFreeRecoversTheRelativePosesAndTheFloor) {
  for (uint64_t seed : {1u, 2u}) {
    const Scenario scenario = MakeScenario(6, false, seed);
    CalibrationResult result = Calibrate(scenario.frames, scenario.initial, CalibrateOptions(), seed);
    const auto errors = GaugeFreeErrors(result.calibration, scenario.rig.truth);
    const auto errors_before = GaugeFreeErrors(scenario.initial, scenario.rig.truth);
    EXPECT_LT(WorstRotationDeg(errors), 0.01) << result.report.ToText();
    EXPECT_LT(WorstTranslationMm(errors), 0.1) << result.report.ToText();
    EXPECT_GT(WorstRotationDeg(errors_before), 1.0);
    EXPECT_LT(result.report.rms_after_mm, 0.1 * result.report.rms_before_mm);
    EXPECT_EQ(result.report.positions_used, 6);
    // Gauge: the floor is z = 0 with z up in the refined world (truth and estimate agree on
    // kinect1's up direction and height), whatever kinect1's initial tilt.
    const Rigid3& estimate = result.calibration.kinects[0].world_from_kinect;
    const Rigid3& truth = scenario.rig.truth.kinects[0].world_from_kinect;
    const Eigen::Vector3d up_estimate = estimate.rotation.conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d up_truth = truth.rotation.conjugate() * Eigen::Vector3d::UnitZ();
    // (The floor is a separate plane fit over the room; its targets are looser than the poses'.)
    EXPECT_LT(std::acos(std::min(1.0, up_estimate.dot(up_truth))) * 180 / 3.14159265, 0.05);
    EXPECT_NEAR(estimate.translation.z(), truth.translation.z(), 2e-3);
    AddGroundTruth(result.calibration, scenario.rig.truth, &result.report);
    EXPECT_NE(result.report.ToText().find("error vs truth"), std::string::npos);
  }
}

TEST(Calibrate, KinectNoiseMeetsTheTargets) {
  const Scenario scenario = MakeScenario(10, true, 5);
  const CalibrationResult result = Calibrate(scenario.frames, scenario.initial, CalibrateOptions(), 5);
  const auto errors = GaugeFreeErrors(result.calibration, scenario.rig.truth);
  EXPECT_LT(WorstRotationDeg(errors), 0.3) << result.report.ToText();
  EXPECT_LT(WorstTranslationMm(errors), 5.0) << result.report.ToText();
  EXPECT_LT(result.report.rms_after_mm, result.report.rms_before_mm);
}

TEST(Calibrate, MorePositionsGiveSmallerErrorsUnderNoise) {
  // Errors averaged over two seeds per count, so one lucky draw does not decide the trend.
  std::vector<double> mean_translation_mm;
  for (int positions : {3, 5, 10}) {
    double sum = 0;
    for (uint64_t seed : {21u, 22u}) {
      const Scenario scenario = MakeScenario(positions, true, seed);
      const CalibrationResult result = Calibrate(scenario.frames, scenario.initial, CalibrateOptions(), seed);
      const auto errors = GaugeFreeErrors(result.calibration, scenario.rig.truth);
      sum += WorstTranslationMm(errors);
      if (positions == 10) {
        EXPECT_LT(WorstRotationDeg(errors), 0.3);
        EXPECT_LT(WorstTranslationMm(errors), 5.0);
      }
    }
    mean_translation_mm.push_back(sum / 2);
    std::printf("positions %d: mean worst translation error %.3f mm\n", positions, sum / 2);
  }
  EXPECT_LT(mean_translation_mm.back(), mean_translation_mm.front());
}

TEST(Calibrate, BadInputNamesTheSource) {
  Scenario scenario = MakeScenario(3, false, 3);
  auto message = [&](const std::vector<KinectTargetFrames>& frames, const Calibration& initial) {
    try {
      Calibrate(frames, initial, CalibrateOptions(), 1);
    } catch (const Error& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  // A Kinect count mismatch.
  Calibration two = scenario.initial;
  two.kinects.pop_back();
  EXPECT_NE(message(scenario.frames, two).find("Kinects"), std::string::npos);
  // Different frame counts.
  auto short_frames = scenario.frames;
  short_frames[2].depth_mm.pop_back();
  EXPECT_NE(message(short_frames, scenario.initial).find("kinect3.oni"), std::string::npos);
  // The sphere never found (an empty room).
  auto empty_room = scenario.frames;
  for (auto& frame : empty_room[1].depth_mm) std::fill(frame.begin(), frame.end(), uint16_t{2000});
  const std::string never = message(empty_room, scenario.initial);
  EXPECT_NE(never.find("kinect2.oni"), std::string::npos) << never;
  EXPECT_NE(never.find("found in none"), std::string::npos) << never;
}

TEST(Calibrate, StageBIsRefusedAsNotBuilt) {
  const auto& binding = CalibrateOptionsBinding();
  EXPECT_THROW(binding.Parse(Config::FromText("[calibrate]\nstage_b = true\n", "x.ini")), Error);
  CalibrateOptions options;
  options.stage_b = true;
  EXPECT_NE(options.Check().find("not built"), std::string::npos);
  // Defaults round-trip through the binding.
  const CalibrateOptions parsed = binding.Parse(Config::FromText("[calibrate]\nhuber_scale_m = 0.02\n", "x.ini"));
  EXPECT_DOUBLE_EQ(parsed.huber_scale_m, 0.02);
  EXPECT_EQ(binding.Format(binding.Parse(Config::FromText("", "x.ini"))), binding.Format(CalibrateOptions()));
}

}  // namespace
}  // namespace cylhon
