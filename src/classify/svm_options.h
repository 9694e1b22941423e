// The [svm] section: libsvm C-SVC training options and the grid search over C and γ (paper §2.3).
#pragma once

#include <string>
#include <vector>

#include "core/config.h"

namespace cylhon {

enum class SvmKernel { kLinear, kRbf };
/// \brief What the grid search maximises over the pooled cross-validation predictions.
enum class GridCriterion { kAuc, kF1 };

/// \brief libsvm C-SVC options (Chang & Lin 2011) and the model selection around it.
struct SvmOptions {
  SvmKernel kernel = SvmKernel::kRbf;  // linear or rbf: K(x, y) = exp(-γ |x - y|²)
  double c = 1.0;                      // C, the soft-margin cost (used when grid_search is off)
  double gamma = 0.0;                  // γ of the RBF kernel; 0 means 1 / D (libsvm's default)
  bool probability = true;             // train Platt's probability model
  // 0: libsvm's own probability model (-b 1: five models on random 4/5 splits); k >= 2: Platt's
  // sigmoid fitted on the decision values of a subject-grouped k-fold split (classify/platt.h)
  int probability_folds = 0;
  bool balance_classes = true;         // weight C per class by the inverse class frequency
  bool grid_search = true;             // choose C (and γ) by subject-grouped cross-validation
  std::string c_grid = "log2:-1:9:2";  // C values: "log2:FROM:TO:STEP" (2^FROM..2^TO) or "a, b, c"
  std::string gamma_grid = "log2:-13:-3:2";  // γ values, same forms (RBF only)
  int folds = 5;                             // k of the subject-grouped k-fold cross-validation
  GridCriterion criterion = GridCriterion::kAuc;  // auc or f1 (at decision value 0)
  double cache_mb = 200.0;                        // libsvm kernel cache size (MB)
  double tolerance = 1e-3;                        // libsvm stopping tolerance (-e)
  bool shrinking = true;                          // libsvm shrinking heuristics (-h)
};
const OptionsBinding<SvmOptions>& SvmOptionsBinding();

/// \brief The values of a grid text ("log2:-1:9:2" or "0.5, 1, 2"), all > 0; throws cylhon::Error
/// naming `key` when the text is malformed.
std::vector<double> ParseGrid(const std::string& text, const std::string& key);

}  // namespace cylhon
