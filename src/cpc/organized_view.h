// One Kinect's frame as an organized cloud in its camera frame, from a depth image (paper eq. 3)
// or from a PCD file, and the oriented, fused clouds built from such views (eq. 4).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/camera.h"

namespace cylhon {

/// \brief A depth image in millimetres (0 = no reading), row-major width × height.
struct DepthImage {
  int width = 640;
  int height = 480;
  std::vector<uint16_t> depth_mm;
};

/// \brief An organized cloud: one point per pixel in the camera frame (x right, y down, z forward,
/// metres); NaN where the pixel has no reading.
struct OrganizedView {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points_in_camera;  // row-major, width × height
};

/// \brief eq. 3: back-projects every pixel of `depth` with the Kinect's intrinsics; readings outside
/// [min_depth_m, max_depth_m] become NaN. Throws cylhon::Error when the image size disagrees with K.
OrganizedView BackProjectDepth(const DepthImage& depth, const Intrinsics& intrinsics,
                               double min_depth_m = 0.0, double max_depth_m = 1e9);

/// \brief Keeps every `stride`-th pixel in u and v (an organized view of (w/stride) × (h/stride)).
OrganizedView Subsample(const OrganizedView& view, int stride);

/// \brief Points with unit normals, each remembering the Kinect (0-based) that saw it.
struct OrientedCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;
  std::vector<int8_t> kinect;  // 0-based index into Calibration::kinects
  size_t size() const { return points.size(); }
  void Append(const OrientedCloud& other);
  /// \brief The subset at `indices` (in order).
  OrientedCloud Select(const std::vector<int>& indices) const;
};

}  // namespace cylhon
