// Refinement of every Kinect's world_from_kinect from the calibration-target session
// (paper §2.1).
//
// Stage A: the sphere is detected in every Kinect's frame of every position (sphere_detector.h:
// RANSAC, then a least-squares fit on every pixel with depth residuals weighted by the Kinect's
// noise model, which also gives each centre's covariance). The radius the sensors see is pooled
// from all detections and every centre fitted again with it (session_radius). Ceres then solves for
// the poses that make every Kinect put each position's centre at the same world point, each
// residual whitened by its detection's covariance so that far (noisier) detections count less
// (sphere_centre_cost.h, Huber loss).
//
// Gauge (the solution is only defined up to one rigid motion of the whole world): Kinect 1's pose
// is held constant, after the world has been levelled on the floor Kinect 1 sees (floor_plane.h) so
// that the refined world keeps the floor at z = 0 with z up; x, y and the heading stay those of
// Kinect 1's initial pose. With floor_from_kinect1 = false (or no floor found) Kinect 1's initial
// pose alone defines the world. The report says which.
//
// Stage B (stage_b = true; stage_b.h): point-to-plane refinement between overlapping views of the
// scene — the first frame of the first stage_b_captures sessions — with stage A's terms kept, same
// gauge. It is off by default: on the simulated train recording it does not improve the errors vs
// ground truth (slightly worse; see stage_b.h — the shared surfaces there are nearly all floor).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "calib/scene_alignment.h"
#include "calib/sphere_detector.h"
#include "core/config.h"
#include "io/calibration_file.h"

namespace cylhon {

/// \brief The [calibrate] section.
struct CalibrateOptions {
  bool refine = true;  // false: calibrate writes the initial calibration as it is (a baseline)
  double sphere_radius_m = 0.15;      // the calibration sphere's radius
  bool refine_radius = false;         // estimate the radius per frame instead of trusting it
  int ransac_iterations = 2000;       // sphere hypotheses per frame
  double inlier_threshold_m = 0.008;  // sphere surface inlier distance (at least; see next)
  double inlier_noise_sigmas =
      3.0;                    // inlier distance in depth-noise sigmas (sigma_z = 1.425e-3 z²)
  double min_coverage = 0.3;  // inliers / silhouette pixels to accept a sphere
  int pixel_stride = 2;       // RANSAC and the detector's checks use every n-th pixel
  double min_depth_m = 0.4;   // readings nearer are ignored
  double max_depth_m = 5.0;   // readings farther are ignored
  int fit_stride = 1;         // the sphere's least squares uses every n-th pixel
  bool weighted_fit = true;   // fit depth along the rays, weighted by the Kinect's noise
  double fit_max_incidence_deg = 75;  // the sphere's least squares leaves out steeper rays
  double lateral_noise_px = 0.4;      // Kinect lateral noise (px), for weighted_fit
  bool session_radius = true;         // fit the centres with the radius all detections agree on
  bool weight_by_covariance = true;   // whiten each centre residual by its fit's covariance
  double huber_scale_sigmas = 3.0;    // Huber loss scale of the whitened centre residuals
  int max_iterations = 100;           // Ceres iterations
  int min_positions = 3;              // each Kinect must see this many positions another Kinect saw
  bool floor_from_kinect1 = true;     // level the world on the floor Kinect 1 sees (gauge)
  double floor_max_tilt_deg = 10.0;   // floor normal within this of Kinect 1's initial up
  bool stage_b = false;               // point-to-plane refinement on the scene after stage A
  int stage_b_captures = 2;           // ... on the first frame of this many sessions
  int stage_b_rounds = 5;             // ... re-matching rounds (outer loop), at most
  int stage_b_block_px = 8;           // ... local planes of block_px² pixels
  double stage_b_max_distance_m = 0.05;      // ... a match's distance along the normal, at most
  double stage_b_max_normal_angle_deg = 20;  // ... a match's normals agree within this
  double stage_b_cauchy_scale_sigmas = 3;    // ... Cauchy loss scale of the whitened residuals
  double stage_b_weight = 1.0;               // ... information of each plane residual times this

  SphereDetectorOptions Detector() const;
  SceneAlignmentOptions SceneAlignment() const;
  /// \brief "" when valid, else what is wrong (naming the key).
  std::string Check() const;
};
const OptionsBinding<CalibrateOptions>& CalibrateOptionsBinding();

/// \brief One Kinect's calibration-target frames: frame m shows sphere position m.
struct KinectTargetFrames {
  std::vector<std::vector<uint16_t>>
      depth_mm;        // row-major width × height of the Kinect's intrinsics
  std::string source;  // the file they came from (for error messages)
};

/// \brief One capture of the scene for stage B: every Kinect's depth frame at the same instant.
struct SceneCapture {
  std::vector<std::vector<uint16_t>> depth_mm;  // [kinect], row-major width × height
  std::string source;                           // where it came from (for error messages)
};

/// \brief Rotation (deg) and translation (mm) between two poses.
struct PoseDifference {
  double rotation_deg = 0;
  double translation_mm = 0;
};
PoseDifference PoseDifferenceOf(const Rigid3& first, const Rigid3& second);

/// \brief One Kinect's part of the report.
struct KinectCalibrationReport {
  int detections = 0;         // frames in which the sphere was found
  int detections_used = 0;    // ... of positions at least one other Kinect also saw
  double rms_before_mm = 0;   // centre disagreement with the initial poses
  double rms_after_mm = 0;    // ... with the refined poses
  PoseDifference correction;  // refined vs initial world_from_kinect
  bool has_truth = false;
  PoseDifference error_vs_truth;          // gauge-free: kinect1_from_kinect<i> vs the truth
  PoseDifference stage_a_error_vs_truth;  // ... after stage A alone (when stage B ran)
};

/// \brief What stage B did.
struct StageBReport {
  int captures = 0;  // scene captures used
  int planes = 0;    // local planes over all captures and Kinects
  int rounds = 0;    // outer (re-matching) rounds run
  int matches = 0;   // matches in the last round
  double rms_before_mm = 0;    // point-to-plane rms of the first round's matches, stage A's poses
  double rms_after_mm = 0;     // ... of the last round's matches, the refined poses
  std::string solver_summary;  // Ceres' report of the last round
};

/// \brief What the calibration did.
struct CalibrationReport {
  int positions = 0;           // frames per Kinect
  int positions_used = 0;      // seen by at least two Kinects
  std::string gauge;           // how the world frame was fixed
  double sphere_radius_m = 0;  // the radius the centres were fitted with
  int radius_detections = 0;   // detections the session radius pools (0: nominal)
  double rms_before_mm = 0;    // all detections
  double rms_after_mm = 0;
  std::vector<KinectCalibrationReport> kinects;
  std::string solver_summary;  // Ceres' one-line report (stage A)
  std::optional<StageBReport> stage_b;  // when stage B ran
  /// \brief Human-readable lines (stdout / log).
  std::string ToText() const;
};

struct CalibrationResult {
  Calibration calibration;
  Calibration stage_a_calibration;  // after stage A (= calibration without stage B)
  CalibrationReport report;
};

/// \brief Refines `initial` from the target frames, then with stage_b on `scene` (no disk access).
/// Throws cylhon::Error naming a Kinect's source when the frame counts or sizes disagree, the
/// sphere is never found, or a Kinect shares too few positions with the others; with stage_b, when
/// `scene` is empty or gives no overlap.
CalibrationResult Calibrate(const std::vector<KinectTargetFrames>& frames_per_kinect,
                            const Calibration& initial, const CalibrateOptions& options,
                            uint64_t seed, const std::vector<SceneCapture>& scene = {});

/// \brief kinect1_from_kinect<i> of `estimate` vs `truth`, for every Kinect (the first is zero).
std::vector<PoseDifference> GaugeFreeErrors(const Calibration& estimate, const Calibration& truth);
/// \brief Fills the report's has_truth / error_vs_truth (and stage_a_error_vs_truth from
/// `stage_a` when given and stage B ran).
void AddGroundTruth(const Calibration& estimate, const Calibration& truth,
                    CalibrationReport* report, const Calibration* stage_a = nullptr);

}  // namespace cylhon
