#include "classify/platt.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace cylhon {
namespace {

// −log-likelihood of the targets under (a, b), written so no exp() overflows.
double NegativeLogLikelihood(const std::vector<double>& decisions,
                             const std::vector<double>& targets, double a, double b) {
  double sum = 0.0;
  for (size_t i = 0; i < decisions.size(); ++i) {
    const double z = a * decisions[i] + b;
    sum += z >= 0.0 ? targets[i] * z + std::log1p(std::exp(-z))
                    : (targets[i] - 1.0) * z + std::log1p(std::exp(z));
  }
  return sum;
}

}  // namespace

double PlattSigmoid::Probability(double decision) const {
  const double z = a * decision + b;
  return z >= 0.0 ? std::exp(-z) / (1.0 + std::exp(-z)) : 1.0 / (1.0 + std::exp(z));
}

PlattSigmoid FitPlattSigmoid(const std::vector<double>& decisions,
                             const std::vector<int>& is_human) {
  CYLHON_CHECK(decisions.size() == is_human.size());
  double humans = 0.0, objects = 0.0;
  for (size_t i = 0; i < decisions.size(); ++i) {
    if (!std::isfinite(decisions[i])) {
      throw Error("Platt fit: decision value " + std::to_string(i) + " is not finite");
    }
    (is_human[i] ? humans : objects) += 1.0;
  }
  if (humans == 0.0 || objects == 0.0) {
    throw Error("Platt fit: " + std::to_string(static_cast<long>(humans)) + " human and " +
                std::to_string(static_cast<long>(objects)) +
                " object values (expected both classes)");
  }
  // Platt's targets: the empirical labels pulled towards 1/2 by one pseudo-count per class.
  const double high = (humans + 1.0) / (humans + 2.0);
  const double low = 1.0 / (objects + 2.0);
  std::vector<double> targets(decisions.size());
  for (size_t i = 0; i < decisions.size(); ++i) targets[i] = is_human[i] ? high : low;

  constexpr int kMaxIterations = 100;
  constexpr double kMinStep = 1e-10;
  constexpr double kRidge = 1e-12;  // keeps the Hessian positive definite
  constexpr double kGradientTolerance = 1e-5;
  PlattSigmoid sigmoid{0.0, std::log((objects + 1.0) / (humans + 1.0))};
  double value = NegativeLogLikelihood(decisions, targets, sigmoid.a, sigmoid.b);
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    double h11 = kRidge, h22 = kRidge, h21 = 0.0, g1 = 0.0, g2 = 0.0;
    for (size_t i = 0; i < decisions.size(); ++i) {
      const double p = sigmoid.Probability(decisions[i]);
      const double q = 1.0 - p;
      const double d2 = p * q;
      const double f = decisions[i];
      h11 += f * f * d2;
      h22 += d2;
      h21 += f * d2;
      const double d1 = targets[i] - p;
      g1 += f * d1;
      g2 += d1;
    }
    if (std::fabs(g1) < kGradientTolerance && std::fabs(g2) < kGradientTolerance) break;
    const double determinant = h11 * h22 - h21 * h21;
    const double da = -(h22 * g1 - h21 * g2) / determinant;
    const double db = -(-h21 * g1 + h11 * g2) / determinant;
    const double slope = g1 * da + g2 * db;
    double step = 1.0;
    bool moved = false;
    while (step >= kMinStep) {
      const double a = sigmoid.a + step * da;
      const double b = sigmoid.b + step * db;
      const double candidate = NegativeLogLikelihood(decisions, targets, a, b);
      if (candidate < value + 1e-4 * step * slope) {
        sigmoid = {a, b};
        value = candidate;
        moved = true;
        break;
      }
      step /= 2.0;
    }
    if (!moved) break;  // the line search cannot improve: (a, b) is as good as it gets
  }
  return sigmoid;
}

}  // namespace cylhon
