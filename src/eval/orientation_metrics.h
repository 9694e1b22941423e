// Orientation metrics (paper §3.4): for each human, the hypothesis with the highest score is its
// estimated front; compare it with the ground truth. Pure functions: no disk.
#pragma once

#include <vector>

namespace cylhon {

/// \brief The smallest angle between two azimuths, in [0, 180] degrees (wraps at 360).
double AngularDistanceDeg(double a_deg, double b_deg);

/// \brief Shares of humans by how far the estimate is from the truth, for N evenly spaced
/// hypotheses.
///
/// With a spacing s = 360 / N, an estimate is "right" when it is the hypothesis nearest the truth
/// (error <= s / 2), "off by 180°" when the error is within s / 2 of 180°, "off by 90°" when within
/// s / 2 of 90° (each item falls in the first class that matches, in this order).
struct OrientationSummary {
  int count = 0;                  // humans evaluated
  int hypotheses = 0;             // N
  double correct = 0.0;           // share right
  double off180 = 0.0;            // share off by 180°
  double off90 = 0.0;             // share off by 90°
  double other = 0.0;             // share in none of the above (only for N > 4)
  double mean_abs_err_deg = 0.0;  // mean of AngularDistanceDeg(estimate, truth)
};

/// \brief The orientation metrics of §3.4 over humans.
/// \param[in] estimate_deg  the argmax hypothesis per human (world azimuth, degrees)
/// \param[in] truth_deg     the true frontal direction per human (degrees); NaN items are skipped
/// \param[in] hypotheses    N, the number of evenly spaced hypotheses (>= 1)
OrientationSummary SummariseOrientation(const std::vector<double>& estimate_deg,
                                        const std::vector<double>& truth_deg, int hypotheses);

}  // namespace cylhon
