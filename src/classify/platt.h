// Platt's probability model fitted on held-out decision values, as an alternative to libsvm's own
// (-b 1), which trains five extra models on random 4/5 splits of the training rows. Here the
// held-out values come from a subject-grouped k-fold split (no person or asset in two folds), so a
// subject's own rows never calibrate it, and k = 2 or 3 costs a fraction of libsvm's five folds.
//
//   std::vector<double> held_out = ...;  // decision values (> 0: human) of rows not trained on
//   const PlattSigmoid sigmoid = FitPlattSigmoid(held_out, is_human);
//   double p = sigmoid.Probability(decision);  // P(human)
#pragma once

#include <vector>

namespace cylhon {

/// \brief P(human | f) = 1 / (1 + exp(a·f + b)) for a decision value f (> 0: human).
struct PlattSigmoid {
  double a = 0.0;
  double b = 0.0;
  double Probability(double decision) const;
};

/// \brief Fits (a, b) by maximum likelihood with Platt's regularised targets ((N₊ + 1)/(N₊ + 2) for
/// humans, 1/(N₋ + 2) for objects), by Newton's method with a backtracking line search (Lin, Lin &
/// Weng 2007, "A note on Platt's probabilistic outputs for support vector machines"). Throws
/// cylhon::Error when the values are empty, not all finite, or hold one class only.
PlattSigmoid FitPlattSigmoid(const std::vector<double>& decisions,
                             const std::vector<int>& is_human);

}  // namespace cylhon
