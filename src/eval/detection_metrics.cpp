#include "eval/detection_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

// A change of one frame's PR counts when the threshold falls to `score`.
struct CurveStep {
  double score = 0;
  size_t frame = 0;
  int64_t detections = 0;  // detections added at this score
  int64_t matched = 0;     // matches added (the frame's matching redone with them)
};

// The steps of one frame: at each distinct score of its detections (highest first), how many
// detections score >= it and how many of those the one-to-one matching pairs with people.
std::vector<CurveStep> FrameSteps(const DetectionFrame& frame, size_t frame_index,
                                  double radius_m) {
  std::vector<FloorDetection> sorted = frame.detections;
  std::stable_sort(
      sorted.begin(), sorted.end(),
      [](const FloorDetection& a, const FloorDetection& b) { return a.score > b.score; });
  std::vector<CurveStep> steps;
  int64_t previous_matched = 0;
  for (size_t end = 0; end < sorted.size();) {
    size_t next = end + 1;
    while (next < sorted.size() && sorted[next].score == sorted[end].score) ++next;
    const std::vector<FloorDetection> above(sorted.begin(), sorted.begin() + next);
    const std::vector<int> match = MatchDetections(above, frame.people, radius_m);
    const int64_t matched = std::count_if(match.begin(), match.end(), [](int p) { return p >= 0; });
    steps.push_back(
        {sorted[end].score, frame_index, int64_t(next - end), matched - previous_matched});
    previous_matched = matched;
    end = next;
  }
  return steps;
}

// The curve from steps sorted by score (highest first), each frame weighted by weight[frame].
std::vector<PrPoint> CurveOfSteps(const std::vector<CurveStep>& steps,
                                  const std::vector<int>& weight, int64_t people) {
  std::vector<PrPoint> curve;
  int64_t detections = 0, matched = 0;
  for (size_t i = 0; i < steps.size();) {
    const double score = steps[i].score;
    for (; i < steps.size() && steps[i].score == score; ++i) {
      detections += steps[i].detections * weight[steps[i].frame];
      matched += steps[i].matched * weight[steps[i].frame];
    }
    if (detections == 0 || (!curve.empty() && curve.back().detections == detections))
      continue;  // only frames of weight 0 so far
    PrPoint point;
    point.threshold = score;
    point.detections = detections;
    point.matched = matched;
    point.precision = detections > 0 ? double(matched) / double(detections) : 1.0;
    point.recall = people > 0 ? double(matched) / double(people) : 0.0;
    curve.push_back(point);
  }
  return curve;
}

struct FrameAtThreshold {
  DetectionCounts counts;
  std::vector<double> facing_errors_deg;
};

FrameAtThreshold AtThreshold(const DetectionFrame& frame, double threshold, double radius_m) {
  FrameAtThreshold out;
  std::vector<FloorDetection> kept;
  for (const FloorDetection& detection : frame.detections)
    if (detection.score >= threshold) kept.push_back(detection);
  const std::vector<int> match = MatchDetections(kept, frame.people, radius_m);
  out.counts.people = int64_t(frame.people.size());
  out.counts.detections = int64_t(kept.size());
  for (size_t d = 0; d < kept.size(); ++d) {
    if (match[d] < 0) continue;
    ++out.counts.matched;
    const double error = AngleDifferenceDeg(kept[d].facing_deg, frame.people[match[d]].frontal_deg);
    if (std::isfinite(error)) out.facing_errors_deg.push_back(error);
  }
  return out;
}

}  // namespace

std::vector<int> MinimumCostAssignment(const std::vector<std::vector<double>>& cost) {
  const size_t rows = cost.size();
  const size_t columns = rows == 0 ? 0 : cost[0].size();
  for (const auto& row : cost) CYLHON_CHECK(row.size() == columns);
  std::vector<int> column_of_row(rows, -1);
  if (rows == 0 || columns == 0) return column_of_row;
  if (rows > columns) {  // solve the transpose: every column gets a row
    std::vector<std::vector<double>> transposed(columns, std::vector<double>(rows));
    for (size_t r = 0; r < rows; ++r)
      for (size_t c = 0; c < columns; ++c) transposed[c][r] = cost[r][c];
    const std::vector<int> row_of_column = MinimumCostAssignment(transposed);
    for (size_t c = 0; c < columns; ++c)
      if (row_of_column[c] >= 0) column_of_row[row_of_column[c]] = int(c);
    return column_of_row;
  }
  // Shortest augmenting paths with row potentials u and column potentials v (reduced costs
  // cost − u − v stay >= 0, and are 0 on assigned pairs). Index 0 is a virtual column that holds
  // the row being inserted; rows and columns are 1-based below.
  const double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0), v(columns + 1, 0);
  std::vector<size_t> row_of(columns + 1, 0), previous_column(columns + 1, 0);
  for (size_t row = 1; row <= rows; ++row) {
    row_of[0] = row;
    size_t column = 0;
    std::vector<double> slack(columns + 1, kInfinity);
    std::vector<bool> visited(columns + 1, false);
    do {
      visited[column] = true;
      const size_t current_row = row_of[column];
      double delta = kInfinity;
      size_t next_column = 0;
      for (size_t c = 1; c <= columns; ++c) {
        if (visited[c]) continue;
        const double reduced = cost[current_row - 1][c - 1] - u[current_row] - v[c];
        if (reduced < slack[c]) {
          slack[c] = reduced;
          previous_column[c] = column;
        }
        if (slack[c] < delta) {
          delta = slack[c];
          next_column = c;
        }
      }
      for (size_t c = 0; c <= columns; ++c) {
        if (visited[c]) {
          u[row_of[c]] += delta;
          v[c] -= delta;
        } else {
          slack[c] -= delta;
        }
      }
      column = next_column;
    } while (row_of[column] != 0);
    do {  // flip the augmenting path
      const size_t before = previous_column[column];
      row_of[column] = row_of[before];
      column = before;
    } while (column != 0);
  }
  for (size_t c = 1; c <= columns; ++c)
    if (row_of[c] != 0) column_of_row[row_of[c] - 1] = int(c - 1);
  return column_of_row;
}

std::vector<int> MatchDetections(const std::vector<FloorDetection>& detections,
                                 const std::vector<FloorPerson>& people, double radius_m) {
  std::vector<int> person_of(detections.size(), -1);
  if (detections.empty() || people.empty()) return person_of;
  // A pair beyond the radius costs more than any set of pairs within it, so the assignment first
  // has the most pairs within the radius, then the least total distance among them.
  const double forbidden = radius_m * double(std::min(detections.size(), people.size()) + 1) + 1.0;
  std::vector<std::vector<double>> cost(detections.size(), std::vector<double>(people.size()));
  for (size_t d = 0; d < detections.size(); ++d) {
    for (size_t p = 0; p < people.size(); ++p) {
      const double distance =
          std::hypot(detections[d].x_m - people[p].x_m, detections[d].y_m - people[p].y_m);
      cost[d][p] = distance <= radius_m ? distance : forbidden;
    }
  }
  const std::vector<int> assignment = MinimumCostAssignment(cost);
  for (size_t d = 0; d < detections.size(); ++d)
    if (assignment[d] >= 0 && cost[d][assignment[d]] <= radius_m) person_of[d] = assignment[d];
  return person_of;
}

double AngleDifferenceDeg(double a_deg, double b_deg) {
  if (!std::isfinite(a_deg) || !std::isfinite(b_deg)) return NAN;
  const double wrapped = std::fmod(std::fabs(a_deg - b_deg), 360.0);
  return wrapped > 180.0 ? 360.0 - wrapped : wrapped;
}

std::vector<PrPoint> PrCurve(const std::vector<DetectionFrame>& frames, double radius_m) {
  std::vector<CurveStep> steps;
  int64_t people = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    const auto frame_steps = FrameSteps(frames[f], f, radius_m);
    steps.insert(steps.end(), frame_steps.begin(), frame_steps.end());
    people += int64_t(frames[f].people.size());
  }
  std::stable_sort(steps.begin(), steps.end(),
                   [](const CurveStep& a, const CurveStep& b) { return a.score > b.score; });
  return CurveOfSteps(steps, std::vector<int>(frames.size(), 1), people);
}

double AveragePrecision(const std::vector<PrPoint>& curve, int64_t people) {
  if (people <= 0) return NAN;
  double area = 0, best_precision_after = 0;
  // From the lowest threshold up: the envelope max_{r' >= r} p(r') grows as recall falls.
  for (size_t i = curve.size(); i-- > 0;) {
    best_precision_after = std::max(best_precision_after, curve[i].precision);
    const double previous_recall = i > 0 ? curve[i - 1].recall : 0.0;
    area += (curve[i].recall - previous_recall) * best_precision_after;
  }
  return area;
}

double RecallAtPrecision(const std::vector<PrPoint>& curve, double precision) {
  double recall = 0;
  for (const PrPoint& point : curve)
    if (point.precision >= precision) recall = std::max(recall, point.recall);
  return recall;
}

double DetectionCounts::Precision() const {
  return detections > 0 ? double(matched) / double(detections) : NAN;
}
double DetectionCounts::Recall() const {
  return people > 0 ? double(matched) / double(people) : NAN;
}
double DetectionCounts::F1() const {
  return detections + people > 0 ? 2.0 * double(matched) / double(detections + people) : NAN;
}
double DetectionCounts::Moda() const {
  if (people <= 0) return NAN;
  const int64_t misses = people - matched, false_positives = detections - matched;
  return 1.0 - double(misses + false_positives) / double(people);
}

DetectionSummary SummariseDetections(const std::vector<DetectionFrame>& frames, double threshold,
                                     double radius_m, int replicates, uint64_t seed, double level) {
  DetectionSummary summary;
  std::vector<CurveStep> steps;
  std::vector<DetectionCounts> frame_counts;
  std::vector<double> facing;
  for (size_t f = 0; f < frames.size(); ++f) {
    const auto frame_steps = FrameSteps(frames[f], f, radius_m);
    steps.insert(steps.end(), frame_steps.begin(), frame_steps.end());
    const FrameAtThreshold at = AtThreshold(frames[f], threshold, radius_m);
    frame_counts.push_back(at.counts);
    summary.counts.people += at.counts.people;
    summary.counts.detections += at.counts.detections;
    summary.counts.matched += at.counts.matched;
    facing.insert(facing.end(), at.facing_errors_deg.begin(), at.facing_errors_deg.end());
  }
  std::stable_sort(steps.begin(), steps.end(),
                   [](const CurveStep& a, const CurveStep& b) { return a.score > b.score; });
  summary.curve = CurveOfSteps(steps, std::vector<int>(frames.size(), 1), summary.counts.people);
  summary.facing_pairs = int64_t(facing.size());
  if (!facing.empty()) {
    summary.facing_mean_deg = std::accumulate(facing.begin(), facing.end(), 0.0) / facing.size();
    std::sort(facing.begin(), facing.end());
    summary.facing_median_deg = Quantile(facing, 0.5);
  }
  const DetectionCounts& all = summary.counts;
  summary.precision = {all.Precision(), all.Precision(), all.Precision()};
  summary.recall = {all.Recall(), all.Recall(), all.Recall()};
  summary.f1 = {all.F1(), all.F1(), all.F1()};
  summary.moda = {all.Moda(), all.Moda(), all.Moda()};
  const double ap = AveragePrecision(summary.curve, all.people);
  summary.average_precision = {ap, ap, ap};
  if (replicates <= 0 || frames.empty()) return summary;

  // Percentile bootstrap over frames: each replicate draws frames with replacement; a frame drawn
  // k times counts k times in the counts and in the curve.
  Rng rng(seed);
  std::uniform_int_distribution<size_t> draw(0, frames.size() - 1);
  std::vector<std::vector<double>> samples(5);
  std::vector<int> weight(frames.size());
  for (int r = 0; r < replicates; ++r) {
    std::fill(weight.begin(), weight.end(), 0);
    for (size_t i = 0; i < frames.size(); ++i) ++weight[draw(rng)];
    DetectionCounts counts;
    for (size_t f = 0; f < frames.size(); ++f) {
      counts.people += weight[f] * frame_counts[f].people;
      counts.detections += weight[f] * frame_counts[f].detections;
      counts.matched += weight[f] * frame_counts[f].matched;
    }
    const double values[5] = {
        counts.Precision(), counts.Recall(), counts.F1(), counts.Moda(),
        AveragePrecision(CurveOfSteps(steps, weight, counts.people), counts.people)};
    for (int s = 0; s < 5; ++s)
      if (std::isfinite(values[s])) samples[s].push_back(values[s]);
  }
  Interval* intervals[5] = {&summary.precision, &summary.recall, &summary.f1, &summary.moda,
                            &summary.average_precision};
  for (int s = 0; s < 5; ++s) SetPercentileBounds(samples[s], level, intervals[s]);
  return summary;
}

}  // namespace cylhon
