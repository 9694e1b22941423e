#include "core/camera.h"

namespace cylhon {

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

Intrinsics Intrinsics::FromK(const Eigen::Matrix3d& K, int width, int height) {
  Intrinsics intrinsics;
  intrinsics.fx = K(0, 0);
  intrinsics.fy = K(1, 1);
  intrinsics.cx = K(0, 2);
  intrinsics.cy = K(1, 2);
  intrinsics.width = width;
  intrinsics.height = height;
  return intrinsics;
}

Eigen::Vector2d Intrinsics::Project(const Eigen::Vector3d& point_in_cam) const {
  return {fx * point_in_cam.x() / point_in_cam.z() + cx, fy * point_in_cam.y() / point_in_cam.z() + cy};
}

Eigen::Vector3d Intrinsics::BackProject(double u, double v, double z_m) const {
  return {z_m * (u - cx) / fx, z_m * (v - cy) / fy, z_m};
}

bool Intrinsics::Contains(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width - 0.5 && pixel.y() < height - 0.5;
}

}  // namespace cylhon
