#include "calib/sphere_detector.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "calib/sphere_fit.h"
#include "calib/sphere_frame.h"
#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

using sphere::CentreCovariance;
using sphere::ForWindow;
using sphere::InlierThreshold;
using sphere::Linearise;
using sphere::NoiseSigma;
using sphere::NormalEquations;
using sphere::Refine;
using sphere::Sample;
using sphere::SampledFrame;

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
