// The calibration's sweep of the number of sphere positions: under Kinect noise the errors fall as
// positions are added, and 10 positions meet the targets (0.3 deg and 5 mm).
#include <gtest/gtest.h>

#include <cstdio>

#include "calib/calibrate.h"
#include "scenario.h"

namespace cylhon {
namespace {

using test::MakeScenario;
using test::Scenario;
using test::WorstRotationDeg;
using test::WorstTranslationMm;

TEST(Calibrate, MorePositionsGiveSmallerErrorsUnderNoise) {
  // Errors averaged over two seeds per count, so one lucky draw does not decide the trend.
  std::vector<double> mean_translation_mm;
  for (int positions : {3, 5, 10}) {
    double sum = 0;
    for (uint64_t seed : {21u, 22u}) {
      const Scenario scenario = MakeScenario(positions, true, seed);
      const CalibrationResult result =
          Calibrate(scenario.frames, scenario.initial, CalibrateOptions(), seed);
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

}  // namespace
}  // namespace cylhon
