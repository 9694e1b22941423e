// What cylhon calibrate reports: pose differences, the gauge-free errors against a ground truth,
// and the report's text.
#include <sstream>

#include "calib/calibrate.h"
#include "core/error.h"

namespace cylhon {

PoseDifference PoseDifferenceOf(const Rigid3& first, const Rigid3& second) {
  return {RotationDifferenceDeg(first, second),
          (first.translation - second.translation).norm() * 1e3};
}

std::vector<PoseDifference> GaugeFreeErrors(const Calibration& estimate, const Calibration& truth) {
  CYLHON_CHECK(estimate.kinects.size() == truth.kinects.size() && !truth.kinects.empty());
  const Rigid3 estimate_kinect1_from_world = estimate.kinects[0].world_from_kinect.Inverse();
  const Rigid3 truth_kinect1_from_world = truth.kinects[0].world_from_kinect.Inverse();
  std::vector<PoseDifference> errors;
  for (size_t k = 0; k < truth.kinects.size(); ++k) {
    errors.push_back(
        PoseDifferenceOf(estimate_kinect1_from_world * estimate.kinects[k].world_from_kinect,
                         truth_kinect1_from_world * truth.kinects[k].world_from_kinect));
  }
  return errors;
}

void AddGroundTruth(const Calibration& estimate, const Calibration& truth,
                    CalibrationReport* report, const Calibration* stage_a) {
  const std::vector<PoseDifference> errors = GaugeFreeErrors(estimate, truth);
  CYLHON_CHECK(errors.size() == report->kinects.size());
  std::vector<PoseDifference> stage_a_errors(errors.size());
  if (stage_a != nullptr && report->stage_b) stage_a_errors = GaugeFreeErrors(*stage_a, truth);
  for (size_t k = 0; k < errors.size(); ++k) {
    report->kinects[k].has_truth = true;
    report->kinects[k].error_vs_truth = errors[k];
    report->kinects[k].stage_a_error_vs_truth = stage_a_errors[k];
  }
}

std::string CalibrationReport::ToText() const {
  std::ostringstream text;
  text.precision(3);
  text << std::fixed;
  text << "calibration: sphere found at " << positions_used << " of " << positions
       << " positions by at least two Kinects\n";
  text << "gauge: " << gauge << "\n";
  text << "sphere radius: " << sphere_radius_m * 1e3 << " mm"
       << (radius_detections > 0 ? " (from " + std::to_string(radius_detections) + " detections)"
                                 : " (nominal)")
       << "\n";
  text << "centre residual rms: " << rms_before_mm << " mm before, " << rms_after_mm
       << " mm after\n";
  text << "solver: " << solver_summary << "\n";
  if (stage_b) {
    text << "stage B: " << stage_b->captures << " captures, " << stage_b->planes << " local planes, "
         << stage_b->matches << " matches after " << stage_b->rounds << " rounds, point-to-plane rms "
         << stage_b->rms_before_mm << " mm before, " << stage_b->rms_after_mm << " mm after\n";
    text << "stage B solver: " << stage_b->solver_summary << "\n";
  }
  for (size_t k = 0; k < kinects.size(); ++k) {
    const KinectCalibrationReport& kinect = kinects[k];
    text << "kinect" << k + 1 << ": " << kinect.detections << " detections ("
         << kinect.detections_used << " used), rms " << kinect.rms_before_mm << " -> "
         << kinect.rms_after_mm << " mm, correction " << kinect.correction.rotation_deg << " deg "
         << kinect.correction.translation_mm << " mm";
    if (kinect.has_truth) {
      text << ", kinect1_from_kinect" << k + 1 << " error vs truth "
           << kinect.error_vs_truth.rotation_deg << " deg " << kinect.error_vs_truth.translation_mm
           << " mm";
      if (stage_b) {
        text << " (stage A alone " << kinect.stage_a_error_vs_truth.rotation_deg << " deg "
             << kinect.stage_a_error_vs_truth.translation_mm << " mm)";
      }
    }
    text << "\n";
  }
  return text.str();
}

}  // namespace cylhon
