#include "eval/paired_bootstrap.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"
#include "core/rng.h"

namespace cylhon {

Interval PairedBootstrapDifference(const std::vector<double>& scores_a,
                                   const std::vector<double>& scores_b,
                                   const std::vector<bool>& is_human, const Statistic& statistic,
                                   int replicates, uint64_t seed, double level) {
  CYLHON_CHECK(scores_a.size() == is_human.size() && scores_b.size() == is_human.size());
  CYLHON_CHECK(level > 0.0 && level < 1.0);
  Interval interval;
  interval.value = statistic(scores_a, is_human) - statistic(scores_b, is_human);
  interval.low = interval.high = interval.value;
  if (replicates <= 0 || is_human.empty()) return interval;
  Rng rng(seed);
  std::uniform_int_distribution<size_t> pick(0, is_human.size() - 1);
  std::vector<double> a(is_human.size()), b(is_human.size()), differences;
  std::vector<bool> truth(is_human.size());
  differences.reserve(replicates);
  for (int replicate = 0; replicate < replicates; ++replicate) {
    for (size_t i = 0; i < is_human.size(); ++i) {
      const size_t drawn = pick(rng);  // one draw for both methods: the pairing
      a[i] = scores_a[drawn], b[i] = scores_b[drawn], truth[i] = is_human[drawn];
    }
    const double difference = statistic(a, truth) - statistic(b, truth);
    if (!std::isnan(difference)) differences.push_back(difference);
  }
  if (differences.empty()) return interval;
  std::sort(differences.begin(), differences.end());
  interval.low = Quantile(differences, 0.5 * (1.0 - level));
  interval.high = Quantile(differences, 1.0 - 0.5 * (1.0 - level));
  return interval;
}

std::string Verdict(const Interval& difference) {
  if (difference.low > 0) return "holds";
  if (difference.high < 0) return "reversed";
  return "not resolved at this size";
}

}  // namespace cylhon
