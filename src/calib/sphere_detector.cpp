#include "calib/sphere_detector.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

// The frame (or a window of it) sampled every `stride` pixels: points (eq. 3), unit rays and which
// cells to fit. Cell (x, y) is pixel (x·stride, y·stride).
struct SampledFrame {
  int stride = 1;   // pixels per cell along u and v
  int x_begin = 0;  // the window's first cell along u ...
  int y_begin = 0;  // ... and along v
  int width = 0;    // cells along u
  int height = 0;   // cells along v
  std::vector<Eigen::Vector3d> points_in_kinect;
  std::vector<Eigen::Vector3d> unit_rays;
  std::vector<char> valid;       // a reading within [min_depth_m, max_depth_m]
  std::vector<char> foreground;  // valid and not the background
  bool Contains(int x, int y) const {
    return x >= x_begin && y >= y_begin && x < x_begin + width && y < y_begin + height;
  }
  int Index(int x, int y) const { return (y - y_begin) * width + (x - x_begin); }
};

double NoiseSigma(const SphereDetectorOptions& options, double z_m) {
  return options.depth_noise_coeff * z_m * z_m;
}

double InlierThreshold(const SphereDetectorOptions& options, double z_m) {
  // Capped: a band wider than a quarter radius lets a plane touching the ball pass for a sphere.
  return std::min(
      0.25 * options.radius_m,
      std::max(options.inlier_threshold_m, options.inlier_noise_sigmas * NoiseSigma(options, z_m)));
}

// The whole frame, or with `centre` only the window of twice its radius around it (what the fits
// around a known centre visit).
SampledFrame Sample(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                    const SphereDetectorOptions& options,
                    const std::vector<uint16_t>& background_mm, int stride,
                    const Eigen::Vector3d* centre = nullptr) {
  SampledFrame frame;
  frame.stride = stride;
  int x_end = (intrinsics.width + stride - 1) / stride;
  int y_end = (intrinsics.height + stride - 1) / stride;
  if (centre != nullptr && centre->z() > options.radius_m) {
    const Eigen::Vector2d pixel = intrinsics.Project(*centre);
    const double half_px =
        2.0 * options.radius_m * std::max(intrinsics.fx, intrinsics.fy) /
        std::sqrt(std::max(centre->squaredNorm() - options.radius_m * options.radius_m, 1e-6));
    frame.x_begin =
        std::clamp(static_cast<int>(std::floor((pixel.x() - half_px) / stride)), 0, x_end);
    frame.y_begin =
        std::clamp(static_cast<int>(std::floor((pixel.y() - half_px) / stride)), 0, y_end);
    x_end = std::clamp(static_cast<int>(std::ceil((pixel.x() + half_px) / stride)) + 1,
                       frame.x_begin, x_end);
    y_end = std::clamp(static_cast<int>(std::ceil((pixel.y() + half_px) / stride)) + 1,
                       frame.y_begin, y_end);
  }
  frame.width = x_end - frame.x_begin;
  frame.height = y_end - frame.y_begin;
  const size_t cells = static_cast<size_t>(frame.width) * frame.height;
  frame.points_in_kinect.resize(cells);
  frame.unit_rays.resize(cells);
  frame.valid.assign(cells, 0);
  frame.foreground.assign(cells, 0);
  for (int y = frame.y_begin; y < y_end; ++y) {
    for (int x = frame.x_begin; x < x_end; ++x) {
      const int u = x * stride, v = y * stride;
      const size_t pixel = static_cast<size_t>(v) * intrinsics.width + u;
      const int cell = frame.Index(x, y);
      frame.unit_rays[cell] = intrinsics.Ray(u, v).normalized();
      const double z_m = depth_mm[pixel] * 1e-3;
      if (depth_mm[pixel] == 0 || z_m < options.min_depth_m || z_m > options.max_depth_m) continue;
      frame.points_in_kinect[cell] = intrinsics.BackProject(u, v, z_m);  // eq. 3
      frame.valid[cell] = 1;
      bool is_foreground = true;
      if (!background_mm.empty() && background_mm[pixel] != 0) {
        const double background_z_m = background_mm[pixel] * 1e-3;
        is_foreground = z_m < background_z_m - options.background_margin_m -
                                  3.0 * NoiseSigma(options, background_z_m);
      }
      frame.foreground[cell] = is_foreground ? 1 : 0;
    }
  }
  return frame;
}

// The centre of the sphere of radius r through three points, on the far side from the camera (the
// visible cap faces the camera, so the centre lies behind the points); false when none exists.
bool SphereThroughPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c, double radius_m, Eigen::Vector3d* centre) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const Eigen::Vector3d normal = ab.cross(ac);
  const double normal_sq = normal.squaredNorm();
  if (normal_sq < 1e-12) return false;
  // Circumcentre of the triangle.
  const Eigen::Vector3d to_circumcentre =
      (ac.squaredNorm() * normal.cross(ab) + ab.squaredNorm() * ac.cross(normal)) /
      (2.0 * normal_sq);
  const double circumradius_sq = to_circumcentre.squaredNorm();
  if (circumradius_sq > radius_m * radius_m) return false;
  const Eigen::Vector3d circumcentre = a + to_circumcentre;
  Eigen::Vector3d unit_normal = normal / std::sqrt(normal_sq);
  if (unit_normal.dot(circumcentre) < 0) unit_normal = -unit_normal;
  *centre = circumcentre + std::sqrt(radius_m * radius_m - circumradius_sq) * unit_normal;
  return true;
}

// How a hypothesis fits the cells around its silhouette.
struct Evaluation {
  int inliers = 0;
  int inside = 0;         // points the ball would hide
  int expected = 0;       // cells whose ray meets the ball
  int ring_valid = 0;     // valid cells just outside the silhouette
  int ring_in_front = 0;  // ... of which lie in front of the ball
  int limb_expected = 0;  // cells whose ray meets the ball's outer part (0.7 r to r off the centre)
  int limb_inliers = 0;   // ... holding an inlier: a plane touching the ball leaves them empty
  double disc_cells = 0;  // cells of the whole silhouette, were it all inside the image
  double sum_sq = 0;      // Σ (‖p − c‖ − r)² over inliers
  double Coverage() const { return expected > 0 ? static_cast<double>(inliers) / expected : 0.0; }
  double FrontFraction() const {
    return ring_valid > 0 ? static_cast<double>(ring_in_front) / ring_valid : 0.0;
  }
  double LimbCoverage() const {
    return limb_expected > 0 ? static_cast<double>(limb_inliers) / limb_expected : 0.0;
  }
  double RmsM() const { return inliers > 0 ? std::sqrt(sum_sq / inliers) : 0.0; }
  int Score() const { return inliers - 2 * inside; }
};

// Visits the cells in the window around the projection of a ball; f(cell, ray distance from
// centre).
template <typename Visit>
void ForWindow(const SampledFrame& frame, const Intrinsics& intrinsics, int stride,
               const Eigen::Vector3d& centre, double radius_m, double window_radii, Visit visit) {
  if (centre.z() <= radius_m) return;
  const Eigen::Vector2d pixel = intrinsics.Project(centre);
  const double half_px = window_radii * radius_m * std::max(intrinsics.fx, intrinsics.fy) /
                         std::sqrt(std::max(centre.squaredNorm() - radius_m * radius_m, 1e-6));
  const int x0 =
      std::max(frame.x_begin, static_cast<int>(std::floor((pixel.x() - half_px) / stride)));
  const int x1 = std::min(frame.x_begin + frame.width - 1,
                          static_cast<int>(std::ceil((pixel.x() + half_px) / stride)));
  const int y0 =
      std::max(frame.y_begin, static_cast<int>(std::floor((pixel.y() - half_px) / stride)));
  const int y1 = std::min(frame.y_begin + frame.height - 1,
                          static_cast<int>(std::ceil((pixel.y() + half_px) / stride)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const int cell = frame.Index(x, y);
      const Eigen::Vector3d& ray = frame.unit_rays[cell];
      const double ray_distance = (centre - centre.dot(ray) * ray).norm();
      visit(cell, ray_distance);
    }
  }
}

Evaluation Evaluate(const SampledFrame& frame, const Intrinsics& intrinsics,
                    const SphereDetectorOptions& options, const Eigen::Vector3d& centre,
                    double radius_m) {
  Evaluation evaluation;
  const double stride = frame.stride;
  const double disc_radius_px = radius_m * intrinsics.fx / std::max(centre.z(), 1e-6);
  evaluation.disc_cells = 3.14159265358979 * disc_radius_px * disc_radius_px / (stride * stride);
  ForWindow(frame, intrinsics, frame.stride, centre, radius_m, 1.7,
            [&](int cell, double ray_distance) {
              if (ray_distance < radius_m) ++evaluation.expected;
              const bool limb = ray_distance < radius_m && ray_distance > 0.7 * radius_m;
              if (limb) ++evaluation.limb_expected;
              if (!frame.valid[cell]) return;
              const Eigen::Vector3d& point = frame.points_in_kinect[cell];
              if (ray_distance > 1.15 * radius_m && ray_distance < 1.6 * radius_m) {
                ++evaluation.ring_valid;
                // The silhouette's rim is at about the centre's depth; the background is behind it.
                if (point.z() < centre.z() - 0.5 * radius_m) ++evaluation.ring_in_front;
              }
              if (!frame.foreground[cell] || ray_distance > 1.1 * radius_m) return;
              const double distance = (point - centre).norm() - radius_m;
              const double threshold = InlierThreshold(options, point.z());
              if (std::abs(distance) < threshold) {
                ++evaluation.inliers;
                if (limb) ++evaluation.limb_inliers;
                evaluation.sum_sq += distance * distance;
              } else if (distance < -threshold) {
                ++evaluation.inside;
              }
            });
  return evaluation;
}

// Why a fit is not the sphere, or "" when it is plausible.
std::string Implausible(const Evaluation& evaluation, const SphereDetectorOptions& options,
                        const Eigen::Vector3d& centre) {
  if (evaluation.inliers < options.min_inliers) {
    return "only " + std::to_string(evaluation.inliers) + " inliers";
  }
  if (evaluation.expected < 0.5 * evaluation.disc_cells)
    return "the fit lies mostly outside the image";
  if (evaluation.Coverage() < options.min_coverage ||
      evaluation.LimbCoverage() < options.min_coverage) {
    return "the fit covers " + std::to_string(evaluation.Coverage()) + " of its silhouette and " +
           std::to_string(evaluation.LimbCoverage()) + " of its rim";
  }
  if (evaluation.FrontFraction() > options.max_front_fraction) {
    return "the fit does not stand out of the background";
  }
  // Residuals of a true fit look like noise (about a third of the inlier band with 3 sigmas); a
  // surface that only grazes the ball spreads them over the whole band.
  if (evaluation.RmsM() > 0.5 * InlierThreshold(options, centre.z())) {
    return "surface residuals " + std::to_string(evaluation.RmsM() * 1e3) + " mm are too large";
  }
  return "";
}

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

// The normal equations of one Gauss-Newton step over the inliers of (centre, radius), residuals d.
struct NormalEquations {
  Eigen::Matrix4d information = Eigen::Matrix4d::Zero();  // Σ w J Jᵀ, J = ∂d/∂(c, r)
  Eigen::Vector4d gradient = Eigen::Vector4d::Zero();     // Σ w J d
  double chi_sq = 0;                                      // Σ w d²
  int count = 0;
};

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

}  // namespace

std::string SphereDetectorOptions::Check() const {
  if (!(radius_m > 0)) return "radius_m must be positive";
  if (!(min_depth_m < max_depth_m)) return "min_depth_m must be below max_depth_m";
  if (pixel_stride < 1) return "pixel_stride must be at least 1";
  if (fit_stride < 1) return "fit_stride must be at least 1";
  if (!(lateral_noise_px >= 0)) return "lateral_noise_px must not be negative";
  if (!(depth_resolution_m >= 0)) return "depth_resolution_m must not be negative";
  if (ransac_iterations < 1) return "ransac_iterations must be at least 1";
  if (!(inlier_threshold_m > 0)) return "inlier_threshold_m must be positive";
  if (!(min_coverage >= 0 && min_coverage <= 1)) return "min_coverage must be in [0, 1]";
  if (!(max_front_fraction >= 0 && max_front_fraction <= 1))
    return "max_front_fraction must be in [0, 1]";
  return "";
}

std::vector<uint16_t> BackgroundDepth(const std::vector<std::vector<uint16_t>>& frames) {
  if (frames.size() < 3) return {};
  const size_t pixels = frames.front().size();
  std::vector<uint16_t> background(pixels, 0);
  std::vector<uint16_t> readings;
  readings.reserve(frames.size());
  for (size_t pixel = 0; pixel < pixels; ++pixel) {
    readings.clear();
    for (const auto& frame : frames) {
      CYLHON_CHECK(frame.size() == pixels);
      if (frame[pixel] != 0) readings.push_back(frame[pixel]);
    }
    if (2 * readings.size() < frames.size()) continue;
    auto middle = readings.begin() + readings.size() / 2;
    std::nth_element(readings.begin(), middle, readings.end());
    background[pixel] = *middle;
  }
  return background;
}

namespace {

// From a centre near the sphere (RANSAC's, or an earlier detection's): the least squares at
// options.radius_m (or a free radius with refine_radius), the free-radius fit, the plausibility
// checks.
void FinishFit(const SampledFrame& frame, const SampledFrame& fit_frame,
               const Intrinsics& intrinsics, const SphereDetectorOptions& options,
               Eigen::Vector3d centre, SphereDetection* detection) {
  const double radius_m = options.radius_m;
  double refined_radius_m = radius_m;
  Refine(fit_frame, intrinsics, options, options.refine_radius, &centre, &refined_radius_m);
  // The surface's own radius, with its standard deviation (SessionRadius pools them).
  Eigen::Vector3d free_centre = centre;
  double free_radius_m = refined_radius_m;
  Refine(fit_frame, intrinsics, options, true, &free_centre, &free_radius_m);
  const NormalEquations free_equations =
      Linearise(fit_frame, intrinsics, options, free_centre, free_radius_m);
  if (free_equations.count > 4) {
    const int dof = free_equations.count - 4;
    const double scale = options.weighted_fit ? std::max(1.0, free_equations.chi_sq / dof)
                                              : free_equations.chi_sq / dof;
    detection->free_radius_m = free_radius_m;
    detection->free_radius_sigma_m = std::sqrt(free_equations.information.inverse()(3, 3) * scale);
  }
  // Shape check: with the radius free, a real sphere keeps about the target's radius, while a patch
  // of floor or wall that grazes the ball drifts towards a flat (large-radius) fit. (The whole
  // visible cap, unweighted, at RANSAC's resolution.)
  Eigen::Vector3d shape_centre = centre;
  double shape_radius_m = refined_radius_m;
  SphereDetectorOptions shape_options = options;
  shape_options.weighted_fit = false;
  shape_options.fit_max_incidence_deg = 90;
  Refine(frame, intrinsics, shape_options, true, &shape_centre, &shape_radius_m);
  const Evaluation final_fit = Evaluate(frame, intrinsics, options, centre, refined_radius_m);
  const Evaluation final_fit_all =
      Evaluate(fit_frame, intrinsics, options, centre, refined_radius_m);
  const NormalEquations equations =
      Linearise(fit_frame, intrinsics, options, centre, refined_radius_m);
  detection->centre_in_kinect = centre;
  detection->radius_m = refined_radius_m;
  detection->inlier_count = final_fit_all.inliers;
  detection->rms_m = final_fit_all.RmsM();
  detection->coverage = final_fit.Coverage();
  if (equations.count > 4) {
    detection->centre_covariance_in_kinect =
        CentreCovariance(equations, options, &detection->reduced_chi_sq);
  }
  detection->reason = Implausible(final_fit, options, centre);
  if (detection->reason.empty() && std::abs(shape_radius_m - radius_m) > 0.2 * radius_m) {
    detection->reason = "the surface's own radius " + std::to_string(shape_radius_m) +
                        " m is far from the target's";
  }
  if (detection->reason.empty() && equations.count <= 4)
    detection->reason = "too few inliers to fit";
  detection->found = detection->reason.empty();
}

SphereDetection DetectSphereOnce(const std::vector<uint16_t>& depth_mm,
                                 const Intrinsics& intrinsics, const SphereDetectorOptions& options,
                                 uint64_t seed, const std::vector<uint16_t>& background_mm) {
  CYLHON_CHECK(options.Check().empty());
  CYLHON_CHECK(depth_mm.size() == static_cast<size_t>(intrinsics.width) * intrinsics.height);
  CYLHON_CHECK(background_mm.empty() || background_mm.size() == depth_mm.size());
  SphereDetection detection;
  detection.background_used = !background_mm.empty();
  // RANSAC and the plausibility checks on every pixel_stride-th pixel; the least squares on every
  // fit_stride-th (all of them by default: the centre's noise falls with the square root of the
  // count).
  const SampledFrame frame =
      Sample(depth_mm, intrinsics, options, background_mm, options.pixel_stride);
  std::vector<int> candidates;
  for (int cell = 0; cell < static_cast<int>(frame.foreground.size()); ++cell) {
    if (frame.foreground[cell]) candidates.push_back(cell);
  }
  if (static_cast<int>(candidates.size()) < options.min_inliers) {
    detection.reason = "too few foreground readings (" + std::to_string(candidates.size()) + ")";
    return detection;
  }

  Rng rng(seed);
  std::uniform_int_distribution<size_t> pick(0, candidates.size() - 1);
  const double radius_m = options.radius_m;
  bool have_best = false;
  int best_score = 0;
  Eigen::Vector3d best_centre = Eigen::Vector3d::Zero();
  for (int iteration = 0; iteration < options.ransac_iterations; ++iteration) {
    const int seed_cell = candidates[pick(rng)];
    const Eigen::Vector3d& first = frame.points_in_kinect[seed_cell];
    // The other two points come from the window a sphere through `first` can cover.
    const int half_cells =
        std::max(1, static_cast<int>(radius_m * intrinsics.fx / first.z() / options.pixel_stride));
    std::uniform_int_distribution<int> offset(-half_cells, half_cells);
    const int seed_x = frame.x_begin + seed_cell % frame.width,
              seed_y = frame.y_begin + seed_cell / frame.width;
    Eigen::Vector3d others[2];
    int found_others = 0;
    for (int attempt = 0; attempt < 30 && found_others < 2; ++attempt) {
      const int x = seed_x + offset(rng), y = seed_y + offset(rng);
      if (!frame.Contains(x, y)) continue;
      const int cell = frame.Index(x, y);
      if (!frame.foreground[cell]) continue;
      const double separation = (frame.points_in_kinect[cell] - first).norm();
      if (separation < 0.2 * radius_m || separation > 2.0 * radius_m) continue;
      others[found_others++] = frame.points_in_kinect[cell];
    }
    if (found_others < 2) continue;
    Eigen::Vector3d centre;
    if (!SphereThroughPoints(first, others[0], others[1], radius_m, &centre)) continue;
    const Evaluation evaluation = Evaluate(frame, intrinsics, options, centre, radius_m);
    if (have_best && evaluation.Score() <= best_score) continue;
    if (!Implausible(evaluation, options, centre).empty()) continue;
    have_best = true;
    best_score = evaluation.Score();
    best_centre = centre;
    // A hypothesis that explains the silhouette and hides (almost) nothing is the ball: the least
    // squares take it from here. (Under noise, about 0.1 % of its points lie 3 sigma inside.) Only
    // a ball wholly in the image ends the search early: one cut by the border explains what little
    // of it is left too easily (a floor patch at the image's edge fits as well).
    if (iteration >= 50 && evaluation.Coverage() > 0.8 &&
        evaluation.inside <= evaluation.inliers / 100 &&
        evaluation.expected >= 0.9 * evaluation.disc_cells)
      break;
  }
  if (!have_best) {
    detection.reason = "no sphere of radius " + std::to_string(radius_m) + " m fits the foreground";
    return detection;
  }

  const SampledFrame fit_frame =
      Sample(depth_mm, intrinsics, options, background_mm, options.fit_stride, &best_centre);
  FinishFit(frame, fit_frame, intrinsics, options, best_centre, &detection);
  return detection;
}

}  // namespace

SphereDetection DetectSphere(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                             const SphereDetectorOptions& options, uint64_t seed,
                             const std::vector<uint16_t>& background_mm) {
  SphereDetection detection = DetectSphereOnce(depth_mm, intrinsics, options, seed, background_mm);
  // The background hides the sphere where the target stood at about the same place in most frames
  // of the session: then look in the whole frame.
  if (!detection.found && !background_mm.empty()) {
    detection = DetectSphereOnce(depth_mm, intrinsics, options, seed, {});
  }
  return detection;
}

SphereDetection RefitSphere(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                            const SphereDetectorOptions& options, const SphereDetection& previous,
                            const std::vector<uint16_t>& background_mm) {
  CYLHON_CHECK(options.Check().empty() && previous.found);
  CYLHON_CHECK(depth_mm.size() == static_cast<size_t>(intrinsics.width) * intrinsics.height);
  const std::vector<uint16_t> no_background;
  const std::vector<uint16_t>& used_background =
      previous.background_used ? background_mm : no_background;
  CYLHON_CHECK(used_background.empty() || used_background.size() == depth_mm.size());
  const Eigen::Vector3d& centre = previous.centre_in_kinect;
  const SampledFrame frame =
      Sample(depth_mm, intrinsics, options, used_background, options.pixel_stride, &centre);
  const SampledFrame fit_frame =
      Sample(depth_mm, intrinsics, options, used_background, options.fit_stride, &centre);
  SphereDetection detection;
  detection.background_used = previous.background_used;
  FinishFit(frame, fit_frame, intrinsics, options, previous.centre_in_kinect, &detection);
  return detection;
}

double SessionRadius(const std::vector<SphereDetection>& detections, double nominal_radius_m,
                     int* used) {
  // Inverse-variance mean of the free radii, twice: the second pass drops radii more than four
  // sigmas (and 2 mm) from the first pass's mean, i.e. fits disturbed by something besides the
  // ball.
  double mean_m = nominal_radius_m;
  for (int pass = 0; pass < 2; ++pass) {
    double weight_sum = 0, weighted_sum = 0;
    int count = 0;
    for (const SphereDetection& detection : detections) {
      if (!detection.found || !(detection.free_radius_sigma_m > 0)) continue;
      const double sigma_m = detection.free_radius_sigma_m;
      if (pass == 1 && std::abs(detection.free_radius_m - mean_m) > std::max(4.0 * sigma_m, 0.002))
        continue;
      weight_sum += 1.0 / (sigma_m * sigma_m);
      weighted_sum += detection.free_radius_m / (sigma_m * sigma_m);
      ++count;
    }
    if (count == 0) break;
    mean_m = weighted_sum / weight_sum;
    if (used != nullptr) *used = count;
  }
  return mean_m;
}

}  // namespace cylhon
