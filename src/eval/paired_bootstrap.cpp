#include "eval/paired_bootstrap.h"

#include <cmath>
#include <random>
#include <utility>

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
  SetPercentileBounds(std::move(differences), level, &interval);
  return interval;
}

namespace {

// Members of each cluster, by method.
std::vector<std::vector<size_t>> Members(const ClusteredScores& method, size_t clusters) {
  CYLHON_CHECK(method.scores.size() == method.is_human.size() &&
               method.cluster.size() == method.is_human.size());
  std::vector<std::vector<size_t>> members(clusters);
  for (size_t i = 0; i < method.cluster.size(); ++i) {
    CYLHON_CHECK(method.cluster[i] < clusters);
    members[method.cluster[i]].push_back(i);
  }
  return members;
}

}  // namespace

Interval PairedClusterBootstrapDifference(const ClusteredScores& a, const ClusteredScores& b,
                                          size_t clusters, const Statistic& statistic,
                                          int replicates, uint64_t seed, double level) {
  CYLHON_CHECK(level > 0.0 && level < 1.0);
  const auto members_a = Members(a, clusters), members_b = Members(b, clusters);
  Interval interval;
  interval.value = statistic(a.scores, a.is_human) - statistic(b.scores, b.is_human);
  interval.low = interval.high = interval.value;
  if (replicates <= 0 || clusters == 0) return interval;
  Rng rng(seed);
  std::uniform_int_distribution<size_t> pick(0, clusters - 1);
  std::vector<double> scores_a, scores_b, differences;
  std::vector<bool> truth_a, truth_b;
  differences.reserve(replicates);
  for (int replicate = 0; replicate < replicates; ++replicate) {
    scores_a.clear(), scores_b.clear(), truth_a.clear(), truth_b.clear();
    for (size_t i = 0; i < clusters; ++i) {
      const size_t drawn = pick(rng);  // one draw for both methods: the pairing
      for (size_t item : members_a[drawn])
        scores_a.push_back(a.scores[item]), truth_a.push_back(a.is_human[item]);
      for (size_t item : members_b[drawn])
        scores_b.push_back(b.scores[item]), truth_b.push_back(b.is_human[item]);
    }
    const double difference = statistic(scores_a, truth_a) - statistic(scores_b, truth_b);
    if (!std::isnan(difference)) differences.push_back(difference);
  }
  SetPercentileBounds(std::move(differences), level, &interval);
  return interval;
}

std::string Verdict(const Interval& difference) {
  if (difference.low > 0) return "holds";
  if (difference.high < 0) return "reversed";
  return "not resolved at this size";
}

}  // namespace cylhon
