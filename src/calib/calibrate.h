// Refinement of every Kinect's world_from_kinect from the calibration-target session (issue 4,
// "Calibration"; paper §2.1): the sphere is detected in every Kinect's frame of every position
// (sphere_detector.h), then stage A solves with Ceres for the poses that make every Kinect put each
// position's centre at the same world point (sphere_centre_cost.h, Huber loss).
//
// Gauge (the solution is only defined up to one rigid motion of the whole world): Kinect 1's pose is
// held constant, after the world has been levelled on the floor Kinect 1 sees (floor_plane.h) so that
// the refined world keeps the floor at z = 0 with z up; x, y and the heading stay those of Kinect 1's
// initial pose. With floor_from_kinect1 = false (or no floor found) Kinect 1's initial pose alone
// defines the world. The report says which.
//
// Stage B (point-to-plane between overlapping views of the scene) is not built: stage_b = true is
// refused by Check().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calib/sphere_detector.h"
#include "core/config.h"
#include "io/calibration_file.h"

namespace cylhon {

/// \brief The [calibrate] section.
struct CalibrateOptions {
  double sphere_radius_m = 0.15;        // the calibration sphere's radius
  bool refine_radius = false;           // estimate the radius per frame instead of trusting it
  int ransac_iterations = 2000;         // sphere hypotheses per frame
  double inlier_threshold_m = 0.008;    // sphere surface inlier distance (at least; see next)
  double inlier_noise_sigmas = 3.0;     // inlier distance in depth-noise sigmas (sigma_z = 1.425e-3 z²)
  double min_coverage = 0.3;            // inliers / silhouette pixels to accept a sphere
  int pixel_stride = 2;                 // detector uses every n-th pixel
  double min_depth_m = 0.4;             // readings nearer are ignored
  double max_depth_m = 5.0;             // readings farther are ignored
  double huber_scale_m = 0.01;          // Huber loss scale of the centre residuals
  int max_iterations = 100;             // Ceres iterations
  int min_positions = 3;                // each Kinect must see this many positions another Kinect saw
  bool floor_from_kinect1 = true;       // level the world on the floor Kinect 1 sees (gauge)
  double floor_max_tilt_deg = 10.0;     // floor normal within this of Kinect 1's initial up
  bool stage_b = false;                 // point-to-plane refinement on the scene (not built)

  SphereDetectorOptions Detector() const;
  /// \brief "" when valid, else what is wrong (naming the key).
  std::string Check() const;
};
const OptionsBinding<CalibrateOptions>& CalibrateOptionsBinding();

/// \brief One Kinect's calibration-target frames: frame m shows sphere position m.
struct KinectTargetFrames {
  std::vector<std::vector<uint16_t>> depth_mm;  // row-major width × height of the Kinect's intrinsics
  std::string source;                           // the file they came from (for error messages)
};

/// \brief Rotation (deg) and translation (mm) between two poses.
struct PoseDifference {
  double rotation_deg = 0;
  double translation_mm = 0;
};

/// \brief One Kinect's part of the report.
struct KinectCalibrationReport {
  int detections = 0;              // frames in which the sphere was found
  int detections_used = 0;         // ... of positions at least one other Kinect also saw
  double rms_before_mm = 0;        // centre disagreement with the initial poses
  double rms_after_mm = 0;         // ... with the refined poses
  PoseDifference correction;       // refined vs initial world_from_kinect
  bool has_truth = false;
  PoseDifference error_vs_truth;   // gauge-free: kinect1_from_kinect<i> vs the truth
};

/// \brief What the calibration did.
struct CalibrationReport {
  int positions = 0;                         // frames per Kinect
  int positions_used = 0;                    // seen by at least two Kinects
  std::string gauge;                         // how the world frame was fixed
  double rms_before_mm = 0;                  // all detections
  double rms_after_mm = 0;
  std::vector<KinectCalibrationReport> kinects;
  std::string solver_summary;                // Ceres' one-line report
  /// \brief Human-readable lines (stdout / log).
  std::string ToText() const;
};

struct CalibrationResult {
  Calibration calibration;
  CalibrationReport report;
};

/// \brief Refines `initial` from the target frames (no disk access). Throws cylhon::Error naming a
/// Kinect's source when the frame counts or sizes disagree, the sphere is never found, or a Kinect
/// shares too few positions with the others.
CalibrationResult Calibrate(const std::vector<KinectTargetFrames>& frames_per_kinect,
                            const Calibration& initial, const CalibrateOptions& options, uint64_t seed);

/// \brief kinect1_from_kinect<i> of `estimate` vs `truth`, for every Kinect (the first is zero).
std::vector<PoseDifference> GaugeFreeErrors(const Calibration& estimate, const Calibration& truth);
/// \brief Fills the report's has_truth / error_vs_truth.
void AddGroundTruth(const Calibration& estimate, const Calibration& truth, CalibrationReport* report);

}  // namespace cylhon
