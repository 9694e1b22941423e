// The [eval] section: how `cylhon evaluate` and the experiments turn scores into metrics.
#pragma once

#include "core/config.h"

namespace cylhon {

struct EvalOptions {
  double threshold = 0.5;           // a candidate is predicted human when its score >= threshold
  int bootstrap_replicates = 1000;  // resamples for the 95 % intervals (0: no intervals)
  double interval_level = 0.95;     // coverage of the bootstrap percentile intervals
};
const OptionsBinding<EvalOptions>& EvalOptionsBinding();

}  // namespace cylhon
