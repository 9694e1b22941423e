// Training the human/object classifier on a descriptor store (paper §2.3): which rows train, the
// grid search over C and γ with subject-grouped cross-validation on training data only, the final
// model.
#pragma once

#include <cstdint>
#include <vector>

#include "classify/svm_model.h"
#include "classify/svm_options.h"
#include "io/stores.h"

namespace cylhon {

/// \brief The training rows: every human's true-front row (true_front == 1) and every object's
/// hypothesis rows (label 0); remnants (label -1) and humans' hypothesis rows are left out.
std::vector<size_t> TrainingRows(const DescriptorSet& set);

/// \brief One (C, γ) of the grid with its cross-validation criterion.
struct GridPoint {
  double c = 0.0;
  double gamma = 0.0;  // the value libsvm used (1 / D when the grid says 0 or the kernel is linear)
  double criterion = 0.0;  // AUC or F1 over the pooled held-out predictions
};

/// \brief Criteria that agree when rounded to this many units are a tie: on a saturated set the
/// cross-validated (or validation) AUCs differ only by float noise around 1.0000, and the choice
/// must not follow that noise.
constexpr double kCriterionTieTolerance = 1e-4;

/// \brief Indices of `values` tied for the best: those whose value rounded to a multiple of
/// `tolerance` equals the largest rounded value (NaN never ties); empty when all are NaN.
std::vector<size_t> TiedForBest(const std::vector<double>& values,
                                double tolerance = kCriterionTieTolerance);

struct GridSearchResult {
  // The best point. Points whose criteria tie within kCriterionTieTolerance (TiedForBest) are
  // broken by the stated rule: the smallest C, then the smallest γ — the most regularised, smoothest
  // of the equally good models — never by float noise or grid order.
  double c = 0.0;
  double gamma = 0.0;
  double criterion = 0.0;  // the chosen point's criterion (unrounded)
  int tied = 1;            // grid points tied for the best (1: no tie)
  int folds = 0;                  // folds actually used (at most the number of subjects)
  std::vector<GridPoint> points;  // every point, in grid order (C outer, γ inner)
};

/// \brief Grid search of options.c_grid × options.gamma_grid (γ only for the RBF kernel): for each
/// point, subject-grouped k-fold cross-validation over `rows` (no probability model, decision
/// values pooled over the held-out folds), scored by options.criterion. Runs `threads` points at
/// once; the result does not depend on it. Throws cylhon::Error when the rows hold fewer than two
/// subjects.
GridSearchResult GridSearch(const DescriptorSet& set, const std::vector<size_t>& rows,
                            const SvmOptions& options, uint64_t seed, int threads = 1);

/// \brief What TrainClassifier did.
struct TrainSummary {
  int human_rows = 0;
  int object_rows = 0;
  int subjects = 0;
  bool searched = false;  // grid search ran (else options.c / options.gamma were used)
  GridSearchResult grid;  // when searched
  double c = 0.0;         // the parameters of the final model
  double gamma = 0.0;
  int probability_folds = 0;  // folds the probability model was fitted on (0: libsvm's own, or none)
  PlattSigmoid platt;         // that fit, when probability_folds > 0
};

/// \brief Selects TrainingRows, runs the grid search when options.grid_search is on, then trains
/// the final model on all training rows (with the probability model when options.probability is
/// on: libsvm's own, or with options.probability_folds = k >= 2 Platt's sigmoid fitted on the
/// decision values of k subject-grouped folds, each scored by the model trained on the others with
/// the final C and γ; those k trainings run on `threads` threads).
SvmModel TrainClassifier(const DescriptorSet& set, const SvmOptions& options, uint64_t seed,
                         int threads = 1, TrainSummary* summary = nullptr);

}  // namespace cylhon
