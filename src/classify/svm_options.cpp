#include "classify/svm_options.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/error.h"

namespace cylhon {
namespace {

bool ParseNumber(const std::string& text, double* value) {
  const char* begin = text.c_str();
  char* end = nullptr;
  *value = std::strtod(begin, &end);
  while (end != nullptr && (*end == ' ' || *end == '\t')) ++end;
  return end != begin && end != nullptr && *end == '\0' && std::isfinite(*value);
}

std::string Trim(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

}  // namespace

std::vector<double> ParseGrid(const std::string& text, const std::string& key) {
  const std::string expected =
      " (expected \"log2:FROM:TO:STEP\" with STEP > 0 and FROM <= TO, or a comma-separated list of "
      "positive numbers)";
  const std::string trimmed = Trim(text);
  std::vector<double> values;
  if (trimmed.rfind("log2:", 0) == 0) {
    std::vector<double> parts;
    std::stringstream stream(trimmed.substr(5));
    std::string part;
    while (std::getline(stream, part, ':')) {
      double value = 0.0;
      if (!ParseNumber(Trim(part), &value))
        throw Error(key + ": '" + text + "' is not a grid" + expected);
      parts.push_back(value);
    }
    if (parts.size() != 3 || parts[2] <= 0.0 || parts[0] > parts[1] ||
        (parts[1] - parts[0]) / parts[2] > 1000.0) {
      throw Error(key + ": '" + text + "' is not a grid" + expected);
    }
    for (double exponent = parts[0]; exponent <= parts[1] + 1e-9; exponent += parts[2]) {
      values.push_back(std::pow(2.0, exponent));
    }
  } else {
    std::stringstream stream(trimmed);
    std::string part;
    while (std::getline(stream, part, ',')) {
      double value = 0.0;
      if (!ParseNumber(Trim(part), &value) || value <= 0.0) {
        throw Error(key + ": '" + text + "' is not a grid" + expected);
      }
      values.push_back(value);
    }
  }
  if (values.empty()) throw Error(key + ": '" + text + "' is an empty grid" + expected);
  return values;
}

const OptionsBinding<SvmOptions>& SvmOptionsBinding() {
  static const auto* binding = [] {
    auto* b = new OptionsBinding<SvmOptions>(
        "svm", "libsvm C-SVC classifier (paper §2.3): kernel, C, gamma and their grid search");
    b->Choice("kernel", &SvmOptions::kernel,
              {{"linear", SvmKernel::kLinear}, {"rbf", SvmKernel::kRbf}},
              "SVM kernel; rbf is exp(-gamma |x - y|^2)")
        .Real("c", &SvmOptions::c, 1e-6, 1e9, "soft-margin cost C (used when grid_search is off)")
        .Real("gamma", &SvmOptions::gamma, 0.0, 1e6,
              "RBF gamma (used when grid_search is off); 0 means 1 / descriptor dimension")
        .Flag("probability", &SvmOptions::probability,
              "train a probability model (Platt's sigmoid); scores are P(human)")
        .Int("probability_folds", &SvmOptions::probability_folds, 0, 100,
             "0: libsvm's own probability model (-b 1: five extra trainings on random 4/5 "
             "splits); k >= 2: the sigmoid fitted on held-out decision values of k "
             "subject-grouped folds (no subject calibrates itself; k = 2 costs about a third "
             "of libsvm's)")
        .Flag("balance_classes", &SvmOptions::balance_classes,
              "weight C per class by the inverse class frequency")
        .Flag("grid_search", &SvmOptions::grid_search,
              "choose C and gamma by subject-grouped k-fold cross-validation on the training data")
        .Text("c_grid", &SvmOptions::c_grid,
              "C values searched: log2:FROM:TO:STEP (powers of two) or a comma-separated list")
        .Text("gamma_grid", &SvmOptions::gamma_grid,
              "gamma values searched (rbf only): log2:FROM:TO:STEP or a comma-separated list")
        .Int("folds", &SvmOptions::folds, 2, 100,
             "k of the cross-validation; no subject is in two folds")
        .Choice("criterion", &SvmOptions::criterion,
                {{"auc", GridCriterion::kAuc}, {"f1", GridCriterion::kF1}},
                "what the grid search maximises over the pooled cross-validation predictions")
        .Real("cache_mb", &SvmOptions::cache_mb, 1.0, 1e5, "libsvm kernel cache size (MB)")
        .Real("tolerance", &SvmOptions::tolerance, 1e-8, 1.0, "libsvm stopping tolerance (-e)")
        .Flag("shrinking", &SvmOptions::shrinking, "libsvm shrinking heuristics (-h)")
        .Check([](const SvmOptions& options) -> std::string {
          if (options.probability_folds == 1) {
            return "[svm] probability_folds: 1 is not a split (expected 0 for libsvm's own "
                   "probability model, or k >= 2 subject-grouped folds)";
          }
          try {
            ParseGrid(options.c_grid, "[svm] c_grid");
            ParseGrid(options.gamma_grid, "[svm] gamma_grid");
          } catch (const Error& error) {
            return error.what();
          }
          return "";
        });
    return b;
  }();
  return *binding;
}

}  // namespace cylhon
