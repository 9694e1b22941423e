// Detection metrics on the floor (the `detection` experiment): per frame, detections are
// matched one-to-one to the labelled people within a radius (0.3 m) by minimum-cost assignment
// (Hungarian algorithm: the largest number of pairs within the radius, and among those the
// smallest total floor distance), then precision, recall, F, MODA and the facing error of matched
// detections at a decision threshold, and the precision-recall curve with its average precision
// over every score threshold. Pure functions: no disk.
//
// The PR curve is exact for one-to-one matching: at each threshold t the detections scoring >= t
// are matched anew (the number of matches of a frame only changes at that frame's own scores, so
// each frame is matched once per distinct score of its detections). Average precision is the area
// under the curve with every-point interpolation (PASCAL VOC 2010 onwards): precision at recall r
// is the best precision at any recall >= r, summed over every recall step, not the 11-point mean.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "eval/metrics.h"

namespace cylhon {

/// \brief A labelled person on the floor (world frame).
struct FloorPerson {
  double x_m = 0;
  double y_m = 0;
  double frontal_deg = 0;  // world azimuth of the front about +z (NaN: unknown)
};

/// \brief A detection on the floor (world frame).
struct FloorDetection {
  double x_m = 0;
  double y_m = 0;
  double score = 0;       // higher is more confident
  double facing_deg = 0;  // world azimuth of the front about +z (NaN: not estimated)
};

/// \brief One frame: its people and every detection (also those below the decision threshold).
struct DetectionFrame {
  std::vector<FloorPerson> people;
  std::vector<FloorDetection> detections;
};

/// \brief Minimum-cost assignment of a rows × columns cost matrix (Hungarian algorithm with
/// potentials, O(n³) for n = max(rows, columns)): every row gets a distinct column when rows <=
/// columns, else every column a distinct row; returns the column of each row (-1 for none).
std::vector<int> MinimumCostAssignment(const std::vector<std::vector<double>>& cost);

/// \brief One-to-one matching of detections to people within radius_m on the floor: the most pairs
/// within the radius, and among those the least total distance. Returns the person of each
/// detection (-1: unmatched).
std::vector<int> MatchDetections(const std::vector<FloorDetection>& detections,
                                 const std::vector<FloorPerson>& people, double radius_m);

/// \brief |a − b| wrapped to [0, 180] degrees.
double AngleDifferenceDeg(double a_deg, double b_deg);

/// \brief One point of a PR curve: predicting the detections that score >= threshold.
struct PrPoint {
  double threshold = 0;
  double precision = 0;  // matched / detections (1 when nothing is predicted)
  double recall = 0;     // matched / people
  int64_t detections = 0;
  int64_t matched = 0;
};

/// \brief The PR curve over every distinct score (highest first; tied scores enter together).
std::vector<PrPoint> PrCurve(const std::vector<DetectionFrame>& frames, double radius_m);
/// \brief Every-point interpolated average precision of a curve (see above); NaN when there are no
/// people.
double AveragePrecision(const std::vector<PrPoint>& curve, int64_t people);
/// \brief The best recall among curve points of precision >= `precision` (0 when none).
double RecallAtPrecision(const std::vector<PrPoint>& curve, double precision);

/// \brief Counts at one threshold.
struct DetectionCounts {
  int64_t people = 0;
  int64_t detections = 0;    // scoring >= threshold
  int64_t matched = 0;       // true positives
  double Precision() const;  // matched / detections; NaN when there are none
  double Recall() const;     // matched / people; NaN when there are none
  double F1() const;         // 2·matched / (detections + people); NaN when both are 0
  double Moda() const;       // 1 − (misses + false positives) / people; NaN when no people
};

/// \brief Everything the experiment reports for one method on one dataset.
struct DetectionSummary {
  DetectionCounts counts;                                   // at the threshold
  Interval precision, recall, f1, moda, average_precision;  // bootstrap over frames
  double facing_mean_deg = NAN;    // mean |facing − frontal| of matched detections, [0, 180]
  double facing_median_deg = NAN;  // NaN when no matched pair has both angles
  int64_t facing_pairs = 0;        // matched pairs with both angles
  std::vector<PrPoint> curve;
};

/// \brief Metrics at `threshold`, the PR curve and AP, with percentile-bootstrap intervals over
/// frames (`replicates` resamples seeded with `seed`; 0: the intervals are the point values).
DetectionSummary SummariseDetections(const std::vector<DetectionFrame>& frames, double threshold,
                                     double radius_m, int replicates, uint64_t seed,
                                     double level = 0.95);

}  // namespace cylhon
