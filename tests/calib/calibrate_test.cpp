#include "calib/calibrate.h"

#include <gtest/gtest.h>

#include "calib/synthetic_target.h"
#include "core/config.h"
#include "scenario.h"

namespace cylhon {
namespace {

using test::MakeScenario;
using test::Scenario;
using test::WorstRotationDeg;
using test::WorstTranslationMm;

TEST(Calibrate, NoiseFreeRecoversTheRelativePosesAndTheFloor) {
  for (uint64_t seed : {1u, 2u}) {
    const Scenario scenario = MakeScenario(6, false, seed);
    CalibrationResult result =
        Calibrate(scenario.frames, scenario.initial, CalibrateOptions(), seed);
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
  const CalibrationResult result =
      Calibrate(scenario.frames, scenario.initial, CalibrateOptions(), 5);
  const auto errors = GaugeFreeErrors(result.calibration, scenario.rig.truth);
  EXPECT_LT(WorstRotationDeg(errors), 0.3) << result.report.ToText();
  EXPECT_LT(WorstTranslationMm(errors), 5.0) << result.report.ToText();
  EXPECT_LT(result.report.rms_after_mm, result.report.rms_before_mm);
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

TEST(Calibrate, SessionRadiusCorrectsAWrongNominalRadius) {
  // The ball is 0.15 m; the config says 0.145. The radius pooled over all detections is the ball's,
  // and the poses meet the targets; trusting the nominal radius moves every centre along its ray.
  const Scenario scenario = MakeScenario(10, true, 5);
  CalibrateOptions options;
  options.sphere_radius_m = 0.145;
  const CalibrationResult pooled = Calibrate(scenario.frames, scenario.initial, options, 5);
  EXPECT_NEAR(pooled.report.sphere_radius_m, 0.15, 1e-3);
  EXPECT_EQ(pooled.report.radius_detections, 30);
  const auto errors = GaugeFreeErrors(pooled.calibration, scenario.rig.truth);
  EXPECT_LT(WorstRotationDeg(errors), 0.3) << pooled.report.ToText();
  EXPECT_LT(WorstTranslationMm(errors), 5.0) << pooled.report.ToText();
  options.session_radius = false;
  const CalibrationResult nominal = Calibrate(scenario.frames, scenario.initial, options, 5);
  EXPECT_DOUBLE_EQ(nominal.report.sphere_radius_m, 0.145);
  EXPECT_GT(WorstTranslationMm(GaugeFreeErrors(nominal.calibration, scenario.rig.truth)),
            WorstTranslationMm(errors));
}

TEST(Calibrate, StageBRunsOnTheSceneAndKeepsNoiseFreeTargets) {
  const Scenario scenario = MakeScenario(6, false, 7);
  // The scene: the empty room (floor; the walls are beyond max_depth_m) seen by every Kinect.
  SceneCapture capture;
  capture.source = "sessions/s0000";
  SyntheticSceneOptions room;
  Rng rng(1);
  for (const auto& kinect : scenario.rig.truth.kinects) {
    capture.depth_mm.push_back(
        RenderTargetDepth(kinect.intrinsics, kinect.world_from_kinect, nullptr, room, &rng));
  }
  CalibrateOptions options;
  options.stage_b = true;
  options.lateral_noise_px = 0;  // noise-free frames
  const CalibrationResult result =
      Calibrate(scenario.frames, scenario.initial, options, 7, {capture});
  ASSERT_TRUE(result.report.stage_b.has_value());
  EXPECT_GT(result.report.stage_b->matches, 500);
  const auto errors = GaugeFreeErrors(result.calibration, scenario.rig.truth);
  EXPECT_LT(WorstRotationDeg(errors), 0.01) << result.report.ToText();
  EXPECT_LT(WorstTranslationMm(errors), 0.1) << result.report.ToText();
  CalibrationReport report = result.report;
  AddGroundTruth(result.calibration, scenario.rig.truth, &report, &result.stage_a_calibration);
  EXPECT_NE(report.ToText().find("stage A alone"), std::string::npos);
  EXPECT_NE(report.ToText().find("stage B:"), std::string::npos);
  // Asked for without a scene: an error naming the key.
  try {
    Calibrate(scenario.frames, scenario.initial, options, 7);
    ADD_FAILURE() << "stage B without a scene";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("stage_b"), std::string::npos);
  }
}

TEST(Calibrate, OptionsBindingRoundTripsAndChecksRanges) {
  const auto& binding = CalibrateOptionsBinding();
  const CalibrateOptions parsed = binding.Parse(Config::FromText(
      "[calibrate]\nhuber_scale_sigmas = 2\nstage_b = true\nstage_b_rounds = 3\n", "x.ini"));
  EXPECT_DOUBLE_EQ(parsed.huber_scale_sigmas, 2.0);
  EXPECT_TRUE(parsed.stage_b);
  EXPECT_EQ(parsed.stage_b_rounds, 3);
  EXPECT_THROW(binding.Parse(Config::FromText("[calibrate]\nstage_b_block_px = 1\n", "x.ini")),
               Error);
  EXPECT_THROW(binding.Parse(Config::FromText("[calibrate]\nfit_stride = 0\n", "x.ini")), Error);
  // Defaults round-trip through the binding.
  EXPECT_EQ(binding.Format(binding.Parse(Config::FromText("", "x.ini"))),
            binding.Format(CalibrateOptions()));
}

}  // namespace
}  // namespace cylhon
