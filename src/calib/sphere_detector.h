// Detection of the calibration target — a sphere of known radius — in one depth frame
// (calibration, stage A input). Pixels are back-projected with eq. 3; an optional background depth
// image (the per-pixel median over the target session, see BackgroundDepth) removes the room. A
// RANSAC over local triples of points proposes centres of a sphere of the known radius; a
// hypothesis is scored by its surface inliers minus the points it would hide (points inside the
// ball), and is only accepted when the ring just outside its silhouette lies behind it (a real
// sphere stands out of the background; a patch of wall or floor does not). The best hypothesis is
// refined by Gauss-Newton least squares over its inliers on every pixel (fit_stride). With
// weighted_fit (the default) the residual is the reading's depth against the depth where its
// pixel's ray meets the ball, weighted by the Kinect's noise (depth noise σ_z ∝ z² along the ray,
// lateral noise across it): it is linear in the depth noise, where the distance ‖p − c‖ − r is not
// (near the rim that one is pushed outwards on average, which biases a free radius by millimetres
// and the centre along the line of sight), and its normal equations give the centre's covariance,
// with which stage A weights the detection. The rim itself (incidence above fit_max_incidence_deg)
// is left out: the lateral noise there decides whether a pixel sees the ball at all, which biases
// what is left.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.h"

namespace cylhon {

/// \brief How to find the sphere in one depth frame.
struct SphereDetectorOptions {
  double radius_m = 0.15;      // the target's radius (known; the simulator's is configurable)
  bool refine_radius = false;  // also estimate the radius in the least-squares refinement
  double min_depth_m = 0.4;    // readings nearer than this are ignored
  double max_depth_m = 5.0;    // readings farther than this are ignored
  int pixel_stride = 2;        // RANSAC and checks use every n-th pixel in u and v
  int fit_stride = 1;          // the least-squares refinement uses every n-th pixel
  bool weighted_fit = true;    // depth residuals along the rays, weighted by their noise
  double fit_max_incidence_deg =
      75;                        // the fit leaves out the rim, where rays meet the ball steeper
  int ransac_iterations = 2000;  // hypotheses per frame
  double inlier_threshold_m = 0.008;    // surface distance of an inlier, at least this ...
  double inlier_noise_sigmas = 3.0;     // ... and at least this many depth-noise sigmas
  double depth_noise_coeff = 1.425e-3;  // Kinect depth noise sigma_z = coeff · z² (1/m)
  double lateral_noise_px = 0.4;  // Kinect lateral noise: sigma of a reading's pixel offset (px)
  double depth_resolution_m = 0.001;  // depth quantisation of the input (mm depth images)
  double min_coverage = 0.3;          // inliers / pixels the silhouette should hold, to accept
  double max_front_fraction = 0.25;   // ring outside the silhouette: fraction allowed in front
  int min_inliers = 30;               // fewer inliers: not found
  double background_margin_m = 0.05;  // with a background: foreground is nearer by this + 3 sigma
  int refine_iterations = 10;         // Gauss-Newton rounds (inliers re-selected each round)

  /// \brief Returns "" when valid, else what is wrong (naming the field).
  std::string Check() const;
};

/// \brief The sphere found in one frame, or found = false with the reason.
struct SphereDetection {
  bool found = false;
  Eigen::Vector3d centre_in_kinect = Eigen::Vector3d::Zero();  // metres, camera frame
  double radius_m = 0;   // the known radius, or the refined one with refine_radius
  int inlier_count = 0;  // points within the inlier threshold of the surface
  double rms_m = 0;      // RMS of ‖p − c‖ − r over the inliers
  double coverage = 0;   // inlier_count / expected pixel count of the silhouette
  // The centre's covariance (m², camera frame) from the weighted least squares; zero when not
  // found.
  Eigen::Matrix3d centre_covariance_in_kinect = Eigen::Matrix3d::Zero();
  double reduced_chi_sq = 0;       // Σ w d² / (inliers − dof): ≈ 1 when the noise model holds
  double free_radius_m = 0;        // the radius a fit with the radius free finds
  double free_radius_sigma_m = 0;  // ... and its standard deviation (0: none)
  bool background_used = false;    // found against the background image (else in the whole frame)
  std::string reason;              // why not found
};

/// \brief The per-pixel median of the valid readings over `frames` (mm, 0 where fewer than half the
/// frames have a reading): the static room behind a moving target. Needs at least 3 frames, else
/// empty.
std::vector<uint16_t> BackgroundDepth(const std::vector<std::vector<uint16_t>>& frames);

/// \brief Finds the sphere in one depth frame (mm, row-major intrinsics.width × height).
/// \param[in] background_mm empty, or a background image from BackgroundDepth (same size)
/// \param[in] seed seeds the RANSAC draws (SeedFor(run seed, frame id))
SphereDetection DetectSphere(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                             const SphereDetectorOptions& options, uint64_t seed,
                             const std::vector<uint16_t>& background_mm = {});

/// \brief Fits `previous` (a found detection in the same frame) again with options.radius_m, from
/// its centre: how stage A re-fits every detection with the session's radius (SessionRadius).
SphereDetection RefitSphere(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                            const SphereDetectorOptions& options, const SphereDetection& previous,
                            const std::vector<uint16_t>& background_mm = {});

/// \brief The target's radius as the sensors see it: the inverse-variance mean of the found
/// detections' free radii (outliers dropped), or `nominal_radius_m` when none has one.
/// \param[out] used how many detections it pools (may be null)
double SessionRadius(const std::vector<SphereDetection>& detections, double nominal_radius_m,
                     int* used);

}  // namespace cylhon
