#include "eval/eval_options.h"

namespace cylhon {

const OptionsBinding<EvalOptions>& EvalOptionsBinding() {
  static const auto* binding = [] {
    auto* b = new OptionsBinding<EvalOptions>(
        "eval", "metrics from scores: decision threshold and bootstrap intervals (paper §3)");
    b->Real("threshold", &EvalOptions::threshold, 0.0, 1.0,
            "a candidate is predicted human when its score (max P(human) over hypotheses) >= this")
        .Int("bootstrap_replicates", &EvalOptions::bootstrap_replicates, 0, 1000000,
             "bootstrap resamples for the confidence intervals (0: none)")
        .Real("interval_level", &EvalOptions::interval_level, 0.5, 0.999,
              "coverage of the bootstrap percentile intervals");
    return b;
  }();
  return *binding;
}

}  // namespace cylhon
