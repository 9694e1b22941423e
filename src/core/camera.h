// The Kinect v1 depth camera: pin-hole intrinsics (paper eq. 2 and 3) and the disparity-to-depth
// relation (eq. 1). The paper's eq. 1 names its constants after the principal point, which is a typo;
// we use z = 1 / (c1 * d + c0) with Burrus's fit for raw 11-bit disparity d (z in metres).
#pragma once

#include <Eigen/Core>

namespace cylhon {

/// \brief Pin-hole intrinsics K = [fx 0 cx; 0 fy cy; 0 0 1] of an image of width × height pixels.
struct Intrinsics {
  double fx = 580.0;  // focal length along u (px)
  double fy = 580.0;  // focal length along v (px)
  double cx = 319.5;  // principal point u (px)
  double cy = 239.5;  // principal point v (px)
  int width = 640;    // image width (px)
  int height = 480;   // image height (px)

  Eigen::Matrix3d K() const;
  static Intrinsics FromK(const Eigen::Matrix3d& K, int width, int height);

  /// \brief eq. 2: pixel (u, v) of a point in the camera frame (z > 0 forward).
  Eigen::Vector2d Project(const Eigen::Vector3d& point_in_cam) const;
  /// \brief eq. 3: the point at depth z_m on the ray through pixel (u, v).
  Eigen::Vector3d BackProject(double u, double v, double z_m) const;
  /// \brief The unit-z ray direction through pixel (u, v): BackProject(u, v, 1).
  Eigen::Vector3d Ray(double u, double v) const { return BackProject(u, v, 1.0); }
  bool Contains(const Eigen::Vector2d& pixel) const;
};

/// \brief eq. 1: Kinect v1 raw disparity d ↔ depth z, z = 1 / (c1 * d + c0).
struct DisparityModel {
  double c1 = -0.0030711016;  // 1/m per disparity unit (Burrus)
  double c0 = 3.3309495161;   // 1/m (Burrus)

  double DepthFromDisparity(double disparity) const { return 1.0 / (c1 * disparity + c0); }
  double DisparityFromDepth(double z_m) const { return (1.0 / z_m - c0) / c1; }
};

}  // namespace cylhon
