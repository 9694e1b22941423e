// Classification metrics (paper §3.1, §3.2; DESIGN §4.5): precision, recall and F at a decision
// threshold, ROC points and the area under them, bootstrap 95 % intervals. Pure functions: no disk.
//
// Conventions: `scores[i]` is the probability that item i is a human, `is_human[i]` its truth; an
// item is predicted human when score >= threshold.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace cylhon {

/// \brief Counts of a binary decision at one threshold.
struct Confusion {
  int64_t true_positives = 0;
  int64_t false_positives = 0;
  int64_t true_negatives = 0;
  int64_t false_negatives = 0;

  /// \brief TP / (TP + FP); 0 when nothing was predicted human.
  double Precision() const;
  /// \brief TP / (TP + FN); 0 when there is no human.
  double Recall() const;
  /// \brief Harmonic mean of precision and recall; 0 when both are 0.
  double F1() const;
  /// \brief (TP + TN) / all; 0 when empty.
  double Accuracy() const;
};

/// \brief The confusion counts at `threshold` (score >= threshold is predicted human).
/// \param[in] scores    probability of the human class per item
/// \param[in] is_human  ground truth per item (same length)
Confusion ConfusionAt(const std::vector<double>& scores, const std::vector<bool>& is_human,
                      double threshold = 0.5);

/// \brief One point of a ROC curve: rates when predicting human for score >= threshold.
struct RocPoint {
  double threshold = 0.0;            // +inf for the first point (nothing predicted human)
  double false_positive_rate = 0.0;  // FP / negatives
  double true_positive_rate = 0.0;   // TP / positives
};

/// \brief The ROC curve from (0, 0) to (1, 1): one point per distinct score, from the highest down,
/// so tied scores move the curve diagonally. Empty when there are no positives or no negatives.
std::vector<RocPoint> RocCurve(const std::vector<double>& scores,
                               const std::vector<bool>& is_human);

/// \brief Area under the ROC curve (trapezoids over RocCurve): the probability that a random human
/// scores above a random object, ties counting one half (the Mann-Whitney statistic). NaN when
/// there are no positives or no negatives.
double Auc(const std::vector<double>& scores, const std::vector<bool>& is_human);

/// \brief The q-quantile (0..1) of sorted values, linearly interpolated between order statistics.
double Quantile(const std::vector<double>& sorted, double q);

/// \brief A point estimate with a bootstrap percentile interval.
struct Interval {
  double value = 0.0;  // the statistic on the full sample
  double low = 0.0;    // 2.5th percentile of the bootstrap replicates (for level 0.95)
  double high = 0.0;   // 97.5th percentile
};

/// \brief The percentile bounds of bootstrap replicates: low and high become the (1 − level)/2 and
/// 1 − (1 − level)/2 quantiles of `replicates` (sorted here); the interval is left as it is when
/// there are none. Every bootstrap of this project (BootstrapInterval, eval/paired_bootstrap.h)
/// ends so.
void SetPercentileBounds(std::vector<double> replicates, double level, Interval* interval);

/// \brief A statistic of (scores, truth), e.g. the AUC or the F1 at a threshold.
using Statistic =
    std::function<double(const std::vector<double>& scores, const std::vector<bool>& is_human)>;

/// \brief Percentile bootstrap: resamples items with replacement `replicates` times from a
/// generator seeded with `seed`; replicates where the statistic is NaN (e.g. no human drawn) are
/// left out.
Interval BootstrapInterval(const std::vector<double>& scores, const std::vector<bool>& is_human,
                           const Statistic& statistic, int replicates, uint64_t seed,
                           double level = 0.95);

/// \brief Precision, recall, F1 and AUC with bootstrap intervals (the same resamples for all four).
struct ClassificationSummary {
  Confusion confusion;  // at the threshold, on the full sample
  Interval precision;
  Interval recall;
  Interval f1;
  Interval auc;
};

/// \brief Every classification metric of DESIGN §4.5 at `threshold`, with `replicates` bootstrap
/// resamples (0: the intervals collapse to the point values).
ClassificationSummary SummariseClassification(const std::vector<double>& scores,
                                              const std::vector<bool>& is_human, double threshold,
                                              int replicates, uint64_t seed, double level = 0.95);

}  // namespace cylhon
