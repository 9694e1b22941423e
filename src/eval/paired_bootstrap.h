// Paired comparisons of two methods on the same items ("does the paper's ordering hold?"):
// the bootstrap interval of the difference statistic(a) − statistic(b), each replicate
// resampling the items once for both methods, so the interval reflects only how the methods differ
// on the same candidates, not how the sample varies; and the verdict the interval supports.
#pragma once

#include <string>
#include <vector>

#include "eval/metrics.h"

namespace cylhon {

/// \brief statistic(scores_a) − statistic(scores_b) with its paired percentile-bootstrap interval.
/// Both score lists describe the same items (same order, same truth). Replicates where either
/// statistic is NaN are left out.
Interval PairedBootstrapDifference(const std::vector<double>& scores_a,
                                   const std::vector<double>& scores_b,
                                   const std::vector<bool>& is_human, const Statistic& statistic,
                                   int replicates, uint64_t seed, double level = 0.95);

/// \brief Scores of one method on items grouped in clusters: item i belongs to cluster[i].
struct ClusteredScores {
  std::vector<double> scores;
  std::vector<bool> is_human;
  std::vector<size_t> cluster;  // in [0, clusters)
};

/// \brief statistic(a) − statistic(b) with a paired bootstrap over clusters, for two methods that
/// score different items of the same clusters (Max-SPC one score per person or object, SPC one per
/// Kinect view of it): each replicate draws `clusters` clusters with replacement and evaluates each
/// method on all of its items of the drawn clusters (a cluster drawn twice counts twice). With one
/// item per cluster for both methods, in cluster order, this is PairedBootstrapDifference (the
/// same draws for the same seed). Replicates where either statistic is NaN are left out.
Interval PairedClusterBootstrapDifference(const ClusteredScores& a, const ClusteredScores& b,
                                          size_t clusters, const Statistic& statistic,
                                          int replicates, uint64_t seed, double level = 0.95);

/// \brief What an interval of a − b says of the claim "a beats b": "holds" (the interval lies above
/// 0), "reversed" (below 0), or "not resolved at this size" (it contains 0).
std::string Verdict(const Interval& difference);

}  // namespace cylhon
