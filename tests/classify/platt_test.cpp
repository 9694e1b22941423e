// Platt's sigmoid fitted on decision values (classify/platt.h): it recovers a known sigmoid from
// labels drawn by it, refuses what it cannot fit, and ranks as the decision values do.
#include "classify/platt.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

TEST(PlattSigmoid, RecoversTheSigmoidTheLabelsWereDrawnFrom) {
  // f uniform in [-4, 4], a label human with probability 1 / (1 + exp(-1.5 f + 0.7)).
  const PlattSigmoid truth{-1.5, 0.7};
  Rng rng(5);
  std::uniform_real_distribution<double> decision(-4.0, 4.0), uniform(0.0, 1.0);
  std::vector<double> values;
  std::vector<int> is_human;
  for (int i = 0; i < 40000; ++i) {
    values.push_back(decision(rng));
    is_human.push_back(uniform(rng) < truth.Probability(values.back()) ? 1 : 0);
  }
  const PlattSigmoid fit = FitPlattSigmoid(values, is_human);
  // Standard errors at this size are about 0.02 (a) and 0.015 (b).
  EXPECT_NEAR(fit.a, truth.a, 0.08);
  EXPECT_NEAR(fit.b, truth.b, 0.06);
  EXPECT_NEAR(fit.Probability(0.0), truth.Probability(0.0), 0.02);
}

TEST(PlattSigmoid, SeparatedClassesGiveASteepButFiniteSigmoid) {
  // Platt's targets ((N+ + 1)/(N+ + 2), 1/(N- + 2)) keep the fit finite on separable values.
  std::vector<double> values;
  std::vector<int> is_human;
  for (int i = 0; i < 50; ++i) {
    values.push_back(1.0 + 0.01 * i);
    is_human.push_back(1);
    values.push_back(-1.0 - 0.01 * i);
    is_human.push_back(0);
  }
  const PlattSigmoid fit = FitPlattSigmoid(values, is_human);
  ASSERT_TRUE(std::isfinite(fit.a) && std::isfinite(fit.b));
  EXPECT_LT(fit.a, 0.0);
  EXPECT_GT(fit.Probability(1.0), 0.95);
  EXPECT_LT(fit.Probability(-1.0), 0.05);
  // Monotone: a larger decision value is never a smaller probability.
  for (double f = -3.0; f < 3.0; f += 0.25)
    EXPECT_LE(fit.Probability(f), fit.Probability(f + 0.25));
}

TEST(PlattSigmoid, OneClassOrANonFiniteValueIsAnError) {
  EXPECT_THROW(FitPlattSigmoid({0.5, 1.0}, {1, 1}), Error);
  EXPECT_THROW(FitPlattSigmoid({}, {}), Error);
  EXPECT_THROW(FitPlattSigmoid({0.5, NAN}, {1, 0}), Error);
}

TEST(PlattSigmoid, ProbabilityDoesNotOverflowFarFromTheBoundary) {
  const PlattSigmoid sigmoid{-2.0, 0.0};
  EXPECT_EQ(sigmoid.Probability(1e6), 1.0);
  EXPECT_EQ(sigmoid.Probability(-1e6), 0.0);
  EXPECT_DOUBLE_EQ(sigmoid.Probability(0.0), 0.5);
}

}  // namespace
}  // namespace cylhon
