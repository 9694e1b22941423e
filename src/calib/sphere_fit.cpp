#include "calib/sphere_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace cylhon::sphere {
namespace {

// The standard deviation of a reading's depth residual z − z_model where its ray meets the ball at
// p (surface normal n), to first order: the depth noise σ_z(z) itself, plus the lateral noise — the
// reading belongs to a ray δu, δv pixels off, where the surface lies deeper by
// (z / f)(n_x δu + n_y δv) / (n · p / z), which grows towards the rim.
double DepthResidualSigma(const SphereDetectorOptions& options, const Intrinsics& intrinsics,
                          const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const double z_m = point.z();
  const double depth_sigma_sq = std::pow(NoiseSigma(options, z_m), 2) +
                                options.depth_resolution_m * options.depth_resolution_m / 12.0;
  const double lateral_sigma_m = options.lateral_noise_px * z_m / intrinsics.fx;
  const double along_ray = normal.dot(point) / z_m;
  return std::sqrt(depth_sigma_sq + lateral_sigma_m * lateral_sigma_m *
                                        normal.head<2>().squaredNorm() / (along_ray * along_ray));
}

}  // namespace

NormalEquations Linearise(const SampledFrame& frame, const Intrinsics& intrinsics,
                          const SphereDetectorOptions& options, const Eigen::Vector3d& centre,
                          double radius_m) {
  NormalEquations equations;
  // A pixel's ray at distance ρ from the centre meets the ball at incidence asin(ρ / r). The depth
  // residual's derivative grows as 1 / cos(incidence): it is not used beyond 85°.
  const double max_incidence_deg =
      std::min(options.fit_max_incidence_deg, options.weighted_fit ? 85.0 : 90.0);
  const double max_ray_distance = radius_m * std::sin(max_incidence_deg * 3.14159265358979 / 180.0);
  ForWindow(
      frame, intrinsics, frame.stride, centre, radius_m, 1.2, [&](int cell, double ray_distance) {
        if (!frame.foreground[cell]) return;
        if (max_incidence_deg < 90.0 && ray_distance >= max_ray_distance) return;
        const Eigen::Vector3d& point = frame.points_in_kinect[cell];
        double residual = 0, weight = 1;
        Eigen::Vector4d jacobian;
        if (options.weighted_fit) {
          // Depth residual: the reading's z against the depth where the pixel's ray meets the
          // model, z_model = t u_z, t = u·c − √(r² − ρ²) (u the unit ray). It is linear in the
          // depth noise (the distance ‖p − c‖ − r is not: near the rim, where the ray is almost
          // tangent, the noise pushes points outwards on average), and its weight 1 / σ² comes from
          // the model, not from the noisy point, so it cannot follow the noise either.
          const Eigen::Vector3d& ray = frame.unit_rays[cell];
          const double along = ray.dot(centre);
          const double half_chord = std::sqrt(radius_m * radius_m - ray_distance * ray_distance);
          const Eigen::Vector3d hit = (along - half_chord) * ray;
          const double model_z = hit.z();
          residual = point.z() - model_z;
          if (std::abs(residual) >= InlierThreshold(options, model_z)) return;
          weight =
              1.0 /
              std::pow(DepthResidualSigma(options, intrinsics, hit, (hit - centre) / radius_m), 2);
          // ∂z_model/∂c = u_z (u + (c − (u·c) u) / √(r² − ρ²)), ∂z_model/∂r = −u_z r / √(r² − ρ²).
          jacobian << -ray.z() * (ray + (centre - along * ray) / half_chord),
              ray.z() * radius_m / half_chord;
        } else {  // the distance to the surface, unweighted
          const Eigen::Vector3d offset = point - centre;
          const double length = offset.norm();
          residual = length - radius_m;
          if (length < 1e-9 || std::abs(residual) >= InlierThreshold(options, point.z())) return;
          jacobian << -offset / length, -1.0;
        }
        equations.information += weight * jacobian * jacobian.transpose();
        equations.gradient += weight * jacobian * residual;
        equations.chi_sq += weight * residual * residual;
        ++equations.count;
      });
  return equations;
}

// Gauss-Newton over the inliers (r too with refine_radius): with weighted_fit on Σ w (z −
// z_model)², w = 1 / DepthResidualSigma² (the maximum-likelihood fit under the Kinect's noise),
// else on Σ (‖p − c‖ − r)².
void Refine(const SampledFrame& frame, const Intrinsics& intrinsics,
            const SphereDetectorOptions& options, bool refine_radius, Eigen::Vector3d* centre,
            double* radius_m) {
  for (int iteration = 0; iteration < options.refine_iterations; ++iteration) {
    const NormalEquations equations = Linearise(frame, intrinsics, options, *centre, *radius_m);
    if (equations.count < 4) return;
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    if (refine_radius) {
      step = -equations.information.ldlt().solve(equations.gradient);
    } else {
      step.head<3>() =
          -equations.information.topLeftCorner<3, 3>().ldlt().solve(equations.gradient.head<3>());
    }
    if (!step.allFinite()) return;
    *centre += step.head<3>();
    *radius_m += step(3);
    if (step.norm() < 1e-9) return;
  }
}

// The centre's covariance: the inverse information (with refine_radius, the radius marginalised
// out) scaled by the residual variance — the fit's reduced χ². With weighted_fit that is ≈ 1 when
// the noise model holds (it is only allowed to inflate the covariance); unweighted, it is the
// residuals' own variance σ̂² (all residuals taken as equally noisy).
Eigen::Matrix3d CentreCovariance(const NormalEquations& equations,
                                 const SphereDetectorOptions& options, double* reduced_chi_sq) {
  const bool refine_radius = options.refine_radius;
  const int dof = equations.count - (refine_radius ? 4 : 3);
  *reduced_chi_sq = dof > 0 ? equations.chi_sq / dof : 1.0;
  const double scale = options.weighted_fit ? std::max(1.0, *reduced_chi_sq) : *reduced_chi_sq;
  Eigen::Matrix3d covariance;
  if (refine_radius) {
    covariance = equations.information.inverse().topLeftCorner<3, 3>();
  } else {
    covariance = equations.information.topLeftCorner<3, 3>().inverse();
  }
  return covariance * scale;
}

}  // namespace cylhon::sphere
