#include "eval/detection_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/rng.h"

namespace cylhon {
namespace {

FloorDetection At(double x, double y, double score, double facing_deg = NAN) {
  return {x, y, score, facing_deg};
}

// The least total cost over every assignment of min(rows, columns) pairs, by brute force.
double BruteForceCost(const std::vector<std::vector<double>>& cost) {
  const size_t rows = cost.size(), columns = cost[0].size();
  std::vector<size_t> order(std::max(rows, columns));
  std::iota(order.begin(), order.end(), 0);
  double best = INFINITY;
  do {
    double total = 0;
    for (size_t r = 0; r < rows; ++r) {
      if (rows <= columns) total += cost[r][order[r]];
    }
    if (rows > columns)
      for (size_t c = 0; c < columns; ++c) total += cost[order[c]][c];
    best = std::min(best, total);
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(MinimumCostAssignment, SolvesAHandMadeMatrix) {
  // Rows 0, 1, 2 take columns 1, 0, 2: 1 + 2 + 2 = 5 (the row minima 1, 0, 2 collide on column 1).
  const std::vector<int> assignment = MinimumCostAssignment({{4, 1, 3}, {2, 0, 5}, {3, 2, 2}});
  EXPECT_EQ(assignment, (std::vector<int>{1, 0, 2}));
}

TEST(MinimumCostAssignment, MatchesBruteForceOnRandomRectangularMatrices) {
  Rng rng(7);
  std::uniform_real_distribution<double> value(0, 10);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t rows = 1 + trial % 5, columns = 1 + (trial / 5) % 5;
    std::vector<std::vector<double>> cost(rows, std::vector<double>(columns));
    for (auto& row : cost)
      for (double& entry : row) entry = value(rng);
    const std::vector<int> assignment = MinimumCostAssignment(cost);
    ASSERT_EQ(assignment.size(), rows);
    double total = 0;
    std::vector<bool> used(columns, false);
    size_t pairs = 0;
    for (size_t r = 0; r < rows; ++r) {
      if (assignment[r] < 0) continue;
      ASSERT_FALSE(used[assignment[r]]) << "column used twice";
      used[assignment[r]] = true;
      total += cost[r][assignment[r]];
      ++pairs;
    }
    EXPECT_EQ(pairs, std::min(rows, columns));
    EXPECT_NEAR(total, BruteForceCost(cost), 1e-9) << rows << "x" << columns;
  }
}

// People A (0, 0) and B (0.4, 0); detections d1 (0.19, 0), nearest A, and d2 (−0.25, 0), near A
// only. Greedy nearest-pair-first takes d1–A (0.19) and leaves d2 and B unmatched; the assignment
// pairs d1–B (0.21) and d2–A (0.25): two matches.
TEST(MatchDetections, HungarianFindsTheMatchesGreedyNearestFirstMisses) {
  const std::vector<FloorPerson> people = {{0, 0, 0}, {0.4, 0, 0}};
  const std::vector<FloorDetection> detections = {At(0.19, 0, 0.9), At(-0.25, 0, 0.5)};
  EXPECT_EQ(MatchDetections(detections, people, 0.3), (std::vector<int>{1, 0}));
  // At 0.9 only d1 counts (matched to A); at 0.5 both: the curve is exact, AP 1. Matching once in
  // score order (VOC's greedy) would make d2 a false positive: AP 0.5.
  const std::vector<DetectionFrame> frames = {{people, detections}};
  const std::vector<PrPoint> curve = PrCurve(frames, 0.3);
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_DOUBLE_EQ(curve[0].precision, 1.0);
  EXPECT_DOUBLE_EQ(curve[0].recall, 0.5);
  EXPECT_DOUBLE_EQ(curve[1].precision, 1.0);
  EXPECT_DOUBLE_EQ(curve[1].recall, 1.0);
  EXPECT_DOUBLE_EQ(AveragePrecision(curve, 2), 1.0);
}

TEST(MatchDetections, NothingBeyondTheRadiusAndOnePersonPerDetection) {
  const std::vector<FloorPerson> people = {{0, 0, 0}};
  EXPECT_EQ(MatchDetections({At(0.31, 0, 1)}, people, 0.3), (std::vector<int>{-1}));
  EXPECT_EQ(MatchDetections({At(0.2, 0, 1), At(0.1, 0, 1)}, people, 0.3),
            (std::vector<int>{-1, 0}));
  EXPECT_TRUE(MatchDetections({}, people, 0.3).empty());
  EXPECT_EQ(MatchDetections({At(0, 0, 1)}, {}, 0.3), (std::vector<int>{-1}));
}

TEST(AngleDifferenceDeg, WrapsToZeroTo180) {
  EXPECT_DOUBLE_EQ(AngleDifferenceDeg(350, 10), 20);
  EXPECT_DOUBLE_EQ(AngleDifferenceDeg(90, 270), 180);
  EXPECT_DOUBLE_EQ(AngleDifferenceDeg(-30, 400), 70);
  EXPECT_TRUE(std::isnan(AngleDifferenceDeg(NAN, 10)));
}

// Frame 1: people (0, 0) and (2, 0); detections 0.9 on the first, 0.8 nowhere, 0.7 on the second.
// Frame 2: a person at (0, 0) and one detection 0.6 nowhere. 3 people.
// Curve: (P 1, R 1/3), (1/2, 1/3), (2/3, 2/3), (1/2, 2/3). AP = 1/3 · 1 + 1/3 · 2/3 = 5/9.
// At 0.65: 3 detections, 2 matched: P = R = F = 2/3; MODA = 1 − (1 miss + 1 FP)/3 = 1/3.
std::vector<DetectionFrame> HandFrames() {
  return {{{{0, 0, 10}, {2, 0, 270}}, {At(0.1, 0, 0.9, 350), At(5, 5, 0.8), At(2, 0.1, 0.7, 90)}},
          {{{0, 0, 0}}, {At(3, 3, 0.6, 0)}}};
}

TEST(PrCurve, HandComputedCurveAndAveragePrecision) {
  const std::vector<PrPoint> curve = PrCurve(HandFrames(), 0.3);
  ASSERT_EQ(curve.size(), 4u);
  const double precision[] = {1.0, 0.5, 2.0 / 3, 0.5};
  const double recall[] = {1.0 / 3, 1.0 / 3, 2.0 / 3, 2.0 / 3};
  const double threshold[] = {0.9, 0.8, 0.7, 0.6};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(curve[i].precision, precision[i]) << i;
    EXPECT_DOUBLE_EQ(curve[i].recall, recall[i]) << i;
    EXPECT_DOUBLE_EQ(curve[i].threshold, threshold[i]) << i;
  }
  EXPECT_NEAR(AveragePrecision(curve, 3), 5.0 / 9, 1e-12);
  EXPECT_NEAR(RecallAtPrecision(curve, 0.6), 2.0 / 3, 1e-12);
  EXPECT_NEAR(RecallAtPrecision(curve, 0.9), 1.0 / 3, 1e-12);
  EXPECT_EQ(RecallAtPrecision(curve, 1.1), 0.0);
}

TEST(SummariseDetections, HandComputedNumbersAtTheThreshold) {
  const DetectionSummary summary = SummariseDetections(HandFrames(), 0.65, 0.3, 0, 1);
  EXPECT_EQ(summary.counts.people, 3);
  EXPECT_EQ(summary.counts.detections, 3);
  EXPECT_EQ(summary.counts.matched, 2);
  EXPECT_NEAR(summary.precision.value, 2.0 / 3, 1e-12);
  EXPECT_NEAR(summary.recall.value, 2.0 / 3, 1e-12);
  EXPECT_NEAR(summary.f1.value, 2.0 / 3, 1e-12);
  EXPECT_NEAR(summary.moda.value, 1.0 / 3, 1e-12);
  EXPECT_NEAR(summary.average_precision.value, 5.0 / 9, 1e-12);
  // Matched pairs: 350 vs 10 (20°) and 90 vs 270 (180°).
  EXPECT_EQ(summary.facing_pairs, 2);
  EXPECT_DOUBLE_EQ(summary.facing_mean_deg, 100);
  EXPECT_DOUBLE_EQ(summary.facing_median_deg, 100);
  EXPECT_EQ(summary.precision.low, summary.precision.value);  // no replicates
}

TEST(SummariseDetections, APerfectDetectorScoresOneEverywhere) {
  std::vector<DetectionFrame> frames;
  Rng rng(3);
  std::uniform_real_distribution<double> where(-3, 3), score(0.5, 1);
  for (int f = 0; f < 20; ++f) {
    DetectionFrame frame;
    for (int p = 0; p < 1 + f % 4; ++p) {
      frame.people.push_back({2.0 * p - 3, where(rng), 30.0 * p});
      frame.detections.push_back(At(frame.people.back().x_m + 0.05, frame.people.back().y_m,
                                    score(rng), frame.people.back().frontal_deg + 5));
    }
    frames.push_back(frame);
  }
  const DetectionSummary summary = SummariseDetections(frames, 0.5, 0.3, 200, 11);
  for (const Interval* interval : {&summary.precision, &summary.recall, &summary.f1, &summary.moda,
                                   &summary.average_precision}) {
    EXPECT_DOUBLE_EQ(interval->value, 1.0);
    EXPECT_DOUBLE_EQ(interval->low, 1.0);
    EXPECT_DOUBLE_EQ(interval->high, 1.0);
  }
  EXPECT_NEAR(summary.facing_mean_deg, 5.0, 1e-9);
}

TEST(SummariseDetections, IntervalsHoldThePointAndRepeatForTheSameSeed) {
  const DetectionSummary summary = SummariseDetections(HandFrames(), 0.65, 0.3, 500, 5);
  for (const Interval* interval :
       {&summary.precision, &summary.recall, &summary.f1, &summary.average_precision}) {
    EXPECT_LE(interval->low, interval->value);
    EXPECT_GE(interval->high, interval->value);
    EXPECT_GE(interval->low, 0.0);
    EXPECT_LE(interval->high, 1.0);
  }
  // The same inputs and seed give the same intervals.
  const DetectionSummary again = SummariseDetections(HandFrames(), 0.65, 0.3, 500, 5);
  EXPECT_EQ(summary.average_precision.low, again.average_precision.low);
  EXPECT_EQ(summary.average_precision.high, again.average_precision.high);
}

}  // namespace
}  // namespace cylhon
