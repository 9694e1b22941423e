// The [calibrate] section: CalibrateOptions' checks, what it hands to the detector and to stage B,
// and its INI binding (configs/default.ini documents every key).
#include "calib/calibrate.h"

namespace cylhon {

SphereDetectorOptions CalibrateOptions::Detector() const {
  SphereDetectorOptions detector;
  detector.radius_m = sphere_radius_m;
  detector.refine_radius = refine_radius;
  detector.ransac_iterations = ransac_iterations;
  detector.inlier_threshold_m = inlier_threshold_m;
  detector.inlier_noise_sigmas = inlier_noise_sigmas;
  detector.min_coverage = min_coverage;
  detector.pixel_stride = pixel_stride;
  detector.fit_stride = fit_stride;
  detector.weighted_fit = weighted_fit;
  detector.fit_max_incidence_deg = fit_max_incidence_deg;
  detector.lateral_noise_px = lateral_noise_px;
  detector.min_depth_m = min_depth_m;
  detector.max_depth_m = max_depth_m;
  return detector;
}

std::string CalibrateOptions::Check() const {
  if (!(min_depth_m < max_depth_m)) return "min_depth_m must be below max_depth_m";
  const std::string detector = Detector().Check();
  if (!detector.empty()) return "detector: " + detector;
  const std::string alignment = SceneAlignment().Check();
  return alignment.empty() ? "" : "stage B: " + alignment;
}

SceneAlignmentOptions CalibrateOptions::SceneAlignment() const {
  SceneAlignmentOptions alignment;
  alignment.block_px = stage_b_block_px;
  alignment.min_depth_m = min_depth_m;
  alignment.max_depth_m = max_depth_m;
  alignment.lateral_noise_px = lateral_noise_px;
  alignment.max_distance_m = stage_b_max_distance_m;
  alignment.max_normal_angle_deg = stage_b_max_normal_angle_deg;
  return alignment;
}

const OptionsBinding<CalibrateOptions>& CalibrateOptionsBinding() {
  static const auto* binding = [] {
    auto* b = new OptionsBinding<CalibrateOptions>(
        "calibrate",
        "Ceres refinement of world_from_kinect from the sphere target (cylhon calibrate)");
    using O = CalibrateOptions;
    b->Real("sphere_radius_m", &O::sphere_radius_m, 0.02, 1.0,
            "the calibration sphere's radius (m)")
        .Flag("refine_radius", &O::refine_radius,
              "estimate the radius per frame instead of trusting it")
        .Int("ransac_iterations", &O::ransac_iterations, 1, 100000, "sphere hypotheses per frame")
        .Real("inlier_threshold_m", &O::inlier_threshold_m, 1e-4, 0.2,
              "sphere surface inlier distance, at least (m)")
        .Real("inlier_noise_sigmas", &O::inlier_noise_sigmas, 0, 20,
              "inlier distance in Kinect depth-noise sigmas (sigma_z = 1.425e-3 z^2)")
        .Real("min_coverage", &O::min_coverage, 0, 1,
              "inliers / silhouette pixels to accept a sphere")
        .Int("pixel_stride", &O::pixel_stride, 1, 16,
             "RANSAC and the detector's checks use every n-th pixel")
        .Real("min_depth_m", &O::min_depth_m, 0, 20, "readings nearer are ignored (m)")
        .Real("max_depth_m", &O::max_depth_m, 0.1, 20, "readings farther are ignored (m)")
        .Int("fit_stride", &O::fit_stride, 1, 16,
             "the sphere's least squares uses every n-th pixel")
        .Flag("weighted_fit", &O::weighted_fit,
              "fit the sphere to the depth readings along their rays, each weighted by the "
              "Kinect's depth and lateral noise (maximum likelihood; else unweighted "
              "point-to-sphere distances)")
        .Real("fit_max_incidence_deg", &O::fit_max_incidence_deg, 10, 90,
              "the sphere's least squares leaves out pixels whose ray meets it steeper (deg)")
        .Real("lateral_noise_px", &O::lateral_noise_px, 0, 5,
              "Kinect lateral noise (px), for weighted_fit")
        .Flag(
            "session_radius", &O::session_radius,
            "fit every centre with the radius all detections agree on (ignored with refine_radius)")
        .Flag("weight_by_covariance", &O::weight_by_covariance,
              "whiten each centre residual by its sphere fit's covariance (else 1 mm for all)")
        .Real("huber_scale_sigmas", &O::huber_scale_sigmas, 0.01, 1000,
              "Huber loss scale of the whitened centre residuals (sigmas)")
        .Int("max_iterations", &O::max_iterations, 1, 10000, "Ceres iterations")
        .Int("min_positions", &O::min_positions, 3, 10000,
             "each Kinect must see this many positions another Kinect also saw")
        .Flag("floor_from_kinect1", &O::floor_from_kinect1,
              "level the world on the floor Kinect 1 sees (else Kinect 1's initial pose is the "
              "world)")
        .Real("floor_max_tilt_deg", &O::floor_max_tilt_deg, 0, 45,
              "floor normal within this of Kinect 1's initial up (deg)")
        .Flag("refine", &O::refine,
              "false: write the initial calibration unrefined, no Ceres (the baseline of the "
              "calibration study, configs/sweeps/calibration.ini)")
        .Flag("stage_b", &O::stage_b,
              "after stage A, point-to-plane refinement between overlapping views of the scene "
              "(off by default: it does not improve the simulated train recording's error vs "
              "ground truth)")
        .Int("stage_b_captures", &O::stage_b_captures, 1, 1000,
             "stage B uses the first frame of this many sessions")
        .Int("stage_b_rounds", &O::stage_b_rounds, 1, 100,
             "stage B re-matching rounds (outer loop), at most")
        .Int("stage_b_block_px", &O::stage_b_block_px, 3, 64,
             "stage B local planes of block_px^2 pixels")
        .Real("stage_b_max_distance_m", &O::stage_b_max_distance_m, 0.001, 1.0,
              "stage B: a match's distance along the normal, at most (m)")
        .Real("stage_b_max_normal_angle_deg", &O::stage_b_max_normal_angle_deg, 1, 89,
              "stage B: a match's normals agree within this (deg)")
        .Real("stage_b_cauchy_scale_sigmas", &O::stage_b_cauchy_scale_sigmas, 0.01, 1000,
              "stage B: Cauchy loss scale of the whitened point-to-plane residuals (sigmas)")
        .Real("stage_b_weight", &O::stage_b_weight, 1e-6, 1e6,
              "stage B: information of each plane residual times this (1: maximum likelihood)")
        .Check([](const O& options) { return options.Check(); });
    return b;
  }();
  return *binding;
}

}  // namespace cylhon
