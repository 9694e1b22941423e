#include "eval/orientation_metrics.h"

#include <cmath>

#include "core/error.h"

namespace cylhon {

double AngularDistanceDeg(double a_deg, double b_deg) {
  double difference = std::fmod(std::fabs(a_deg - b_deg), 360.0);
  if (difference > 180.0) difference = 360.0 - difference;
  return difference;
}

OrientationSummary SummariseOrientation(const std::vector<double>& estimate_deg,
                                        const std::vector<double>& truth_deg, int hypotheses) {
  CYLHON_CHECK(estimate_deg.size() == truth_deg.size());
  CYLHON_CHECK(hypotheses >= 1);
  OrientationSummary summary;
  summary.hypotheses = hypotheses;
  // A little slack so an error of exactly half the spacing (truth midway) counts as nearest.
  const double half_spacing_deg = 180.0 / hypotheses + 1e-6;
  int correct = 0, off180 = 0, off90 = 0, other = 0;
  double error_sum_deg = 0.0;
  for (size_t i = 0; i < estimate_deg.size(); ++i) {
    if (std::isnan(truth_deg[i]) || std::isnan(estimate_deg[i])) continue;
    const double error_deg = AngularDistanceDeg(estimate_deg[i], truth_deg[i]);
    error_sum_deg += error_deg;
    ++summary.count;
    if (error_deg <= half_spacing_deg) {
      ++correct;
    } else if (180.0 - error_deg <= half_spacing_deg) {
      ++off180;
    } else if (std::fabs(error_deg - 90.0) <= half_spacing_deg) {
      ++off90;
    } else {
      ++other;
    }
  }
  if (summary.count == 0) return summary;
  const double count = summary.count;
  summary.correct = correct / count;
  summary.off180 = off180 / count;
  summary.off90 = off90 / count;
  summary.other = other / count;
  summary.mean_abs_err_deg = error_sum_deg / count;
  return summary;
}

}  // namespace cylhon
