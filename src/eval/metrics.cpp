#include "eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

double Ratio(int64_t numerator, int64_t denominator) {
  return denominator == 0 ? 0.0 : static_cast<double>(numerator) / static_cast<double>(denominator);
}

}  // namespace

double Quantile(const std::vector<double>& sorted, double q) {
  CYLHON_CHECK(!sorted.empty());
  const double position = q * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

double Confusion::Precision() const {
  return Ratio(true_positives, true_positives + false_positives);
}
double Confusion::Recall() const { return Ratio(true_positives, true_positives + false_negatives); }
double Confusion::F1() const {
  const double precision = Precision();
  const double recall = Recall();
  return precision + recall == 0.0 ? 0.0 : 2.0 * precision * recall / (precision + recall);
}
double Confusion::Accuracy() const {
  return Ratio(true_positives + true_negatives,
               true_positives + false_positives + true_negatives + false_negatives);
}

Confusion ConfusionAt(const std::vector<double>& scores, const std::vector<bool>& is_human,
                      double threshold) {
  CYLHON_CHECK(scores.size() == is_human.size());
  Confusion confusion;
  for (size_t i = 0; i < scores.size(); ++i) {
    const bool predicted_human = scores[i] >= threshold;
    if (is_human[i]) {
      (predicted_human ? confusion.true_positives : confusion.false_negatives)++;
    } else {
      (predicted_human ? confusion.false_positives : confusion.true_negatives)++;
    }
  }
  return confusion;
}

std::vector<RocPoint> RocCurve(const std::vector<double>& scores,
                               const std::vector<bool>& is_human) {
  CYLHON_CHECK(scores.size() == is_human.size());
  const int64_t positives = std::count(is_human.begin(), is_human.end(), true);
  const int64_t negatives = static_cast<int64_t>(is_human.size()) - positives;
  if (positives == 0 || negatives == 0) return {};

  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return scores[a] > scores[b]; });

  std::vector<RocPoint> curve;
  curve.push_back({std::numeric_limits<double>::infinity(), 0.0, 0.0});
  int64_t true_positives = 0;
  int64_t false_positives = 0;
  for (size_t begin = 0; begin < order.size();) {
    // A group of tied scores enters the prediction together: one diagonal step.
    size_t end = begin;
    while (end < order.size() && scores[order[end]] == scores[order[begin]]) {
      (is_human[order[end]] ? true_positives : false_positives)++;
      ++end;
    }
    curve.push_back({scores[order[begin]], Ratio(false_positives, negatives),
                     Ratio(true_positives, positives)});
    begin = end;
  }
  return curve;
}

double Auc(const std::vector<double>& scores, const std::vector<bool>& is_human) {
  const std::vector<RocPoint> curve = RocCurve(scores, is_human);
  if (curve.empty()) return std::numeric_limits<double>::quiet_NaN();
  double area = 0.0;
  for (size_t i = 1; i < curve.size(); ++i) {
    // Trapezoids: a diagonal step over tied scores counts each tied (human, object) pair as 1/2.
    area += (curve[i].false_positive_rate - curve[i - 1].false_positive_rate) * 0.5 *
            (curve[i].true_positive_rate + curve[i - 1].true_positive_rate);
  }
  return area;
}

Interval BootstrapInterval(const std::vector<double>& scores, const std::vector<bool>& is_human,
                           const Statistic& statistic, int replicates, uint64_t seed,
                           double level) {
  CYLHON_CHECK(scores.size() == is_human.size());
  CYLHON_CHECK(level > 0.0 && level < 1.0);
  Interval interval;
  interval.value = statistic(scores, is_human);
  interval.low = interval.high = interval.value;
  if (replicates <= 0 || scores.empty()) return interval;

  Rng rng(seed);
  std::uniform_int_distribution<size_t> pick(0, scores.size() - 1);
  std::vector<double> values;
  values.reserve(replicates);
  std::vector<double> resampled_scores(scores.size());
  std::vector<bool> resampled_truth(scores.size());
  for (int replicate = 0; replicate < replicates; ++replicate) {
    for (size_t i = 0; i < scores.size(); ++i) {
      const size_t drawn = pick(rng);
      resampled_scores[i] = scores[drawn];
      resampled_truth[i] = is_human[drawn];
    }
    const double value = statistic(resampled_scores, resampled_truth);
    if (!std::isnan(value)) values.push_back(value);
  }
  SetPercentileBounds(std::move(values), level, &interval);
  return interval;
}

void SetPercentileBounds(std::vector<double> replicates, double level, Interval* interval) {
  if (replicates.empty()) return;
  std::sort(replicates.begin(), replicates.end());
  interval->low = Quantile(replicates, 0.5 * (1.0 - level));
  interval->high = Quantile(replicates, 1.0 - 0.5 * (1.0 - level));
}

ClassificationSummary SummariseClassification(const std::vector<double>& scores,
                                              const std::vector<bool>& is_human, double threshold,
                                              int replicates, uint64_t seed, double level) {
  ClassificationSummary summary;
  summary.confusion = ConfusionAt(scores, is_human, threshold);
  // The same seed for each statistic: every interval comes from the same resamples.
  auto at_threshold = [threshold](double (Confusion::*metric)() const) {
    return [threshold, metric](const std::vector<double>& s, const std::vector<bool>& h) {
      return (ConfusionAt(s, h, threshold).*metric)();
    };
  };
  summary.precision = BootstrapInterval(scores, is_human, at_threshold(&Confusion::Precision),
                                        replicates, seed, level);
  summary.recall = BootstrapInterval(scores, is_human, at_threshold(&Confusion::Recall), replicates,
                                     seed, level);
  summary.f1 =
      BootstrapInterval(scores, is_human, at_threshold(&Confusion::F1), replicates, seed, level);
  summary.auc = BootstrapInterval(scores, is_human, Auc, replicates, seed, level);
  return summary;
}

}  // namespace cylhon
