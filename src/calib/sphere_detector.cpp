#include "calib/sphere_detector.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

// The frame sampled every `stride` pixels: points (eq. 3), unit rays and which cells to fit.
struct SampledFrame {
  int width = 0;   // cells along u
  int height = 0;  // cells along v
  std::vector<Eigen::Vector3d> points_in_kinect;
  std::vector<Eigen::Vector3d> unit_rays;
  std::vector<char> valid;       // a reading within [min_depth_m, max_depth_m]
  std::vector<char> foreground;  // valid and not the background
  int Index(int x, int y) const { return y * width + x; }
};

double NoiseSigma(const SphereDetectorOptions& options, double z_m) {
  return options.depth_noise_coeff * z_m * z_m;
}

double InlierThreshold(const SphereDetectorOptions& options, double z_m) {
  // Capped: a band wider than a quarter radius lets a plane touching the ball pass for a sphere.
  return std::min(0.25 * options.radius_m,
                  std::max(options.inlier_threshold_m, options.inlier_noise_sigmas * NoiseSigma(options, z_m)));
}

SampledFrame Sample(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                    const SphereDetectorOptions& options, const std::vector<uint16_t>& background_mm) {
  SampledFrame frame;
  const int stride = options.pixel_stride;
  frame.width = (intrinsics.width + stride - 1) / stride;
  frame.height = (intrinsics.height + stride - 1) / stride;
  const size_t cells = static_cast<size_t>(frame.width) * frame.height;
  frame.points_in_kinect.resize(cells);
  frame.unit_rays.resize(cells);
  frame.valid.assign(cells, 0);
  frame.foreground.assign(cells, 0);
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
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
bool SphereThroughPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         double radius_m, Eigen::Vector3d* centre) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const Eigen::Vector3d normal = ab.cross(ac);
  const double normal_sq = normal.squaredNorm();
  if (normal_sq < 1e-12) return false;
  // Circumcentre of the triangle.
  const Eigen::Vector3d to_circumcentre =
      (ac.squaredNorm() * normal.cross(ab) + ab.squaredNorm() * ac.cross(normal)) / (2.0 * normal_sq);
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
  int inside = 0;          // points the ball would hide
  int expected = 0;        // cells whose ray meets the ball
  int ring_valid = 0;      // valid cells just outside the silhouette
  int ring_in_front = 0;   // ... of which lie in front of the ball
  int limb_expected = 0;   // cells whose ray meets the ball's outer part (0.7 r to r off the centre)
  int limb_inliers = 0;    // ... holding an inlier: a plane touching the ball leaves them empty
  double disc_cells = 0;   // cells of the whole silhouette, were it all inside the image
  double sum_sq = 0;       // Σ (‖p − c‖ − r)² over inliers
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

// Visits the cells in the window around the projection of a ball; f(cell, ray distance from centre).
template <typename Visit>
void ForWindow(const SampledFrame& frame, const Intrinsics& intrinsics, int stride,
               const Eigen::Vector3d& centre, double radius_m, double window_radii, Visit visit) {
  if (centre.z() <= radius_m) return;
  const Eigen::Vector2d pixel = intrinsics.Project(centre);
  const double half_px = window_radii * radius_m * std::max(intrinsics.fx, intrinsics.fy) /
                         std::sqrt(std::max(centre.squaredNorm() - radius_m * radius_m, 1e-6));
  const int x0 = std::max(0, static_cast<int>(std::floor((pixel.x() - half_px) / stride)));
  const int x1 = std::min(frame.width - 1, static_cast<int>(std::ceil((pixel.x() + half_px) / stride)));
  const int y0 = std::max(0, static_cast<int>(std::floor((pixel.y() - half_px) / stride)));
  const int y1 = std::min(frame.height - 1, static_cast<int>(std::ceil((pixel.y() + half_px) / stride)));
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
  const double stride = options.pixel_stride;
  const double disc_radius_px = radius_m * intrinsics.fx / std::max(centre.z(), 1e-6);
  evaluation.disc_cells = 3.14159265358979 * disc_radius_px * disc_radius_px / (stride * stride);
  ForWindow(frame, intrinsics, options.pixel_stride, centre, radius_m, 1.7,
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
  if (evaluation.expected < 0.5 * evaluation.disc_cells) return "the fit lies mostly outside the image";
  if (evaluation.Coverage() < options.min_coverage || evaluation.LimbCoverage() < options.min_coverage) {
    return "the fit covers " + std::to_string(evaluation.Coverage()) + " of its silhouette and " +
           std::to_string(evaluation.LimbCoverage()) + " of its rim";
  }
  if (evaluation.FrontFraction() > options.max_front_fraction) {
    return "the fit does not stand out of the background";
  }
  // Residuals of a true fit look like noise (about a third of the inlier band with 3 sigmas); a surface that only
  // grazes the ball spreads them over the whole band.
  if (evaluation.RmsM() > 0.5 * InlierThreshold(options, centre.z())) {
    return "surface residuals " + std::to_string(evaluation.RmsM() * 1e3) + " mm are too large";
  }
  return "";
}

// Gauss-Newton on Σ (‖p − c‖ − r)² over the inliers (r too with refine_radius).
void Refine(const SampledFrame& frame, const Intrinsics& intrinsics, const SphereDetectorOptions& options,
            bool refine_radius, Eigen::Vector3d* centre, double* radius_m) {
  for (int iteration = 0; iteration < options.refine_iterations; ++iteration) {
    Eigen::Matrix4d normal_matrix = Eigen::Matrix4d::Zero();
    Eigen::Vector4d gradient = Eigen::Vector4d::Zero();
    int count = 0;
    ForWindow(frame, intrinsics, options.pixel_stride, *centre, *radius_m, 1.2,
              [&](int cell, double) {
                if (!frame.foreground[cell]) return;
                const Eigen::Vector3d offset = frame.points_in_kinect[cell] - *centre;
                const double length = offset.norm();
                const double distance = length - *radius_m;
                if (length < 1e-9 ||
                    std::abs(distance) >= InlierThreshold(options, frame.points_in_kinect[cell].z())) {
                  return;
                }
                Eigen::Vector4d jacobian;
                jacobian << -offset / length, -1.0;
                normal_matrix += jacobian * jacobian.transpose();
                gradient += jacobian * distance;
                ++count;
              });
    if (count < 4) return;
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    if (refine_radius) {
      step = -normal_matrix.ldlt().solve(gradient);
    } else {
      step.head<3>() = -normal_matrix.topLeftCorner<3, 3>().ldlt().solve(gradient.head<3>());
    }
    if (!step.allFinite()) return;
    *centre += step.head<3>();
    *radius_m += step(3);
    if (step.norm() < 1e-9) return;
  }
}

}  // namespace

std::string SphereDetectorOptions::Check() const {
  if (!(radius_m > 0)) return "radius_m must be positive";
  if (!(min_depth_m < max_depth_m)) return "min_depth_m must be below max_depth_m";
  if (pixel_stride < 1) return "pixel_stride must be at least 1";
  if (ransac_iterations < 1) return "ransac_iterations must be at least 1";
  if (!(inlier_threshold_m > 0)) return "inlier_threshold_m must be positive";
  if (!(min_coverage >= 0 && min_coverage <= 1)) return "min_coverage must be in [0, 1]";
  if (!(max_front_fraction >= 0 && max_front_fraction <= 1)) return "max_front_fraction must be in [0, 1]";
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

SphereDetection DetectSphereOnce(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                                 const SphereDetectorOptions& options, uint64_t seed,
                                 const std::vector<uint16_t>& background_mm) {
  CYLHON_CHECK(options.Check().empty());
  CYLHON_CHECK(depth_mm.size() == static_cast<size_t>(intrinsics.width) * intrinsics.height);
  CYLHON_CHECK(background_mm.empty() || background_mm.size() == depth_mm.size());
  SphereDetection detection;
  const SampledFrame frame = Sample(depth_mm, intrinsics, options, background_mm);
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
    const int half_cells = std::max(
        1, static_cast<int>(radius_m * intrinsics.fx / first.z() / options.pixel_stride));
    std::uniform_int_distribution<int> offset(-half_cells, half_cells);
    const int seed_x = seed_cell % frame.width, seed_y = seed_cell / frame.width;
    Eigen::Vector3d others[2];
    int found_others = 0;
    for (int attempt = 0; attempt < 30 && found_others < 2; ++attempt) {
      const int x = seed_x + offset(rng), y = seed_y + offset(rng);
      if (x < 0 || y < 0 || x >= frame.width || y >= frame.height) continue;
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
    if (iteration >= 50 && evaluation.Coverage() > 0.9 && evaluation.inside == 0) break;
  }
  if (!have_best) {
    detection.reason = "no sphere of radius " + std::to_string(radius_m) + " m fits the foreground";
    return detection;
  }

  double refined_radius_m = radius_m;
  Refine(frame, intrinsics, options, options.refine_radius, &best_centre, &refined_radius_m);
  // Shape check: with the radius free, a real sphere keeps about the target's radius, while a patch
  // of floor or wall that grazes the ball drifts towards a flat (large-radius) fit.
  Eigen::Vector3d free_centre = best_centre;
  double free_radius_m = refined_radius_m;
  Refine(frame, intrinsics, options, true, &free_centre, &free_radius_m);
  const Evaluation final_fit = Evaluate(frame, intrinsics, options, best_centre, refined_radius_m);
  detection.centre_in_kinect = best_centre;
  detection.radius_m = refined_radius_m;
  detection.inlier_count = final_fit.inliers;
  detection.rms_m = final_fit.inliers > 0 ? std::sqrt(final_fit.sum_sq / final_fit.inliers) : 0.0;
  detection.coverage = final_fit.Coverage();
  detection.reason = Implausible(final_fit, options, best_centre);
  if (detection.reason.empty() && std::abs(free_radius_m - radius_m) > 0.2 * radius_m) {
    detection.reason = "the surface's own radius " + std::to_string(free_radius_m) +
                       " m is far from the target's";
  }
  detection.found = detection.reason.empty();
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

}  // namespace cylhon
