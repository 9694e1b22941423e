// The least-squares part of the sphere detector: Gauss-Newton over the inliers of a ball
// (weighted by the Kinect noise model along the ray, or unweighted on the surface distance) and the
// centre's covariance. Internal to src/calib/ (sphere_detector.cpp calls it).
#pragma once

#include <Eigen/Core>

#include "calib/sphere_frame.h"

namespace cylhon::sphere {

/// \brief The normal equations of one Gauss-Newton step over the inliers of (centre, radius),
/// residuals d.
struct NormalEquations {
  Eigen::Matrix4d information = Eigen::Matrix4d::Zero();  // Σ w J Jᵀ, J = ∂d/∂(c, r)
  Eigen::Vector4d gradient = Eigen::Vector4d::Zero();     // Σ w J d
  double chi_sq = 0;                                      // Σ w d²
  int count = 0;
};

/// \brief The normal equations at (centre, radius_m) over the foreground cells of `frame`.
NormalEquations Linearise(const SampledFrame& frame, const Intrinsics& intrinsics,
                          const SphereDetectorOptions& options, const Eigen::Vector3d& centre,
                          double radius_m);

/// \brief Gauss-Newton over the inliers (r too with refine_radius): with weighted_fit on
/// Σ w (z − z_model)², w = 1 / σ² of the depth residual (the maximum-likelihood fit under the
/// Kinect's noise), else on Σ (‖p − c‖ − r)².
void Refine(const SampledFrame& frame, const Intrinsics& intrinsics,
            const SphereDetectorOptions& options, bool refine_radius, Eigen::Vector3d* centre,
            double* radius_m);

/// \brief The centre's covariance from `equations` at the fit, scaled by the reduced χ² (returned
/// in `reduced_chi_sq`).
Eigen::Matrix3d CentreCovariance(const NormalEquations& equations,
                                 const SphereDetectorOptions& options, double* reduced_chi_sq);

}  // namespace cylhon::sphere
