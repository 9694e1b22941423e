// The sampled depth frame the sphere detector (sphere_detector.cpp) and its least-squares fit
// (sphere_fit.cpp) share: points, unit rays and masks every `stride` pixels, the detector's noise
// model and the window walk around a ball's projection. Internal to src/calib/.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "calib/sphere_detector.h"
#include "core/camera.h"

namespace cylhon::sphere {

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

/// \brief The Kinect depth noise σ_z at depth z (the detector's quadratic model).
inline double NoiseSigma(const SphereDetectorOptions& options, double z_m) {
  return options.depth_noise_coeff * z_m * z_m;
}

/// \brief The band |‖p − c‖ − r| < threshold of a surface inlier at depth z.
inline double InlierThreshold(const SphereDetectorOptions& options, double z_m) {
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
                    const Eigen::Vector3d* centre = nullptr);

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

}  // namespace cylhon::sphere
