#include "eval/orientation_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/rng.h"

namespace cylhon {
namespace {

TEST(AngularDistance, WrapsAt360AndIsSymmetric) {
  EXPECT_DOUBLE_EQ(AngularDistanceDeg(350.0, 10.0), 20.0);
  EXPECT_DOUBLE_EQ(AngularDistanceDeg(10.0, 350.0), 20.0);
  EXPECT_DOUBLE_EQ(AngularDistanceDeg(-90.0, 270.0), 0.0);
  EXPECT_DOUBLE_EQ(AngularDistanceDeg(0.0, 180.0), 180.0);
  EXPECT_DOUBLE_EQ(AngularDistanceDeg(720.0 + 45.0, 0.0), 45.0);

  Rng rng(3);
  std::uniform_real_distribution<double> angle(-1000.0, 1000.0);
  std::uniform_int_distribution<int> turns(-3, 3);
  for (int trial = 0; trial < 1000; ++trial) {
    const double a = angle(rng);
    const double b = angle(rng);
    const double distance = AngularDistanceDeg(a, b);
    EXPECT_GE(distance, 0.0);
    EXPECT_LE(distance, 180.0);
    EXPECT_NEAR(distance, AngularDistanceDeg(b, a), 1e-9);
    EXPECT_NEAR(distance, AngularDistanceDeg(a + 360.0 * turns(rng), b), 1e-9);
  }
}

TEST(Orientation, FourHypothesesHandCounted) {
  // Truth 10°: estimates 0 (right), 90 (off 90), 180 (off 180), 270 (off 90), 360 (right), NaN
  // truth skipped.
  const std::vector<double> estimate = {0.0, 90.0, 180.0, 270.0, 360.0, 0.0};
  const std::vector<double> truth = {10.0, 10.0, 10.0, 10.0, 10.0, NAN};
  const OrientationSummary summary = SummariseOrientation(estimate, truth, 4);
  EXPECT_EQ(summary.count, 5);
  EXPECT_EQ(summary.hypotheses, 4);
  EXPECT_DOUBLE_EQ(summary.correct, 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(summary.off90, 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(summary.off180, 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(summary.other, 0.0);
  EXPECT_DOUBLE_EQ(summary.mean_abs_err_deg, (10.0 + 80.0 + 170.0 + 100.0 + 10.0) / 5.0);
}

TEST(Orientation, SharesSumToOneForAnyHypothesisCount) {
  Rng rng(5);
  std::uniform_real_distribution<double> angle(0.0, 360.0);
  for (int hypotheses : {4, 8, 16}) {
    std::vector<double> estimate, truth;
    std::uniform_int_distribution<int> pick(0, hypotheses - 1);
    for (int i = 0; i < 300; ++i) {
      estimate.push_back(pick(rng) * 360.0 / hypotheses);
      truth.push_back(angle(rng));
    }
    const OrientationSummary summary = SummariseOrientation(estimate, truth, hypotheses);
    EXPECT_NEAR(summary.correct + summary.off90 + summary.off180 + summary.other, 1.0, 1e-12);
    if (hypotheses == 4) {
      EXPECT_EQ(summary.other, 0.0);
    }
    // Choosing the hypothesis nearest each truth is always right.
    std::vector<double> nearest;
    for (double t : truth) {
      nearest.push_back(std::round(t / (360.0 / hypotheses)) * (360.0 / hypotheses));
    }
    EXPECT_DOUBLE_EQ(SummariseOrientation(nearest, truth, hypotheses).correct, 1.0);
  }
}

}  // namespace
}  // namespace cylhon
