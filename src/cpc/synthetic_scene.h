// Analytic test scenes for the reconstruction (tests and benchmark): planes, vertical cylinders and
// axis-aligned boxes, seen by virtual Kinects through per-pixel ray intersection (no renderer).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cpc/organized_view.h"
#include "io/calibration_file.h"

namespace cylhon {

/// \brief A scene in the world frame (floor z = 0, z up).
struct SyntheticScene {
  struct Plane {
    Eigen::Vector3d normal;  // unit
    double offset = 0;       // normal · x + offset = 0
  };
  struct Cylinder {  // vertical, standing on the floor, with a top cap
    Eigen::Vector2d center_xy = Eigen::Vector2d::Zero();
    double radius_m = 0.2;
    double height_m = 1.7;
  };
  struct Box {  // axis-aligned
    Eigen::Vector3d min_corner = Eigen::Vector3d::Zero();
    Eigen::Vector3d max_corner = Eigen::Vector3d::Ones();
  };
  std::vector<Plane> planes;
  std::vector<Cylinder> cylinders;
  std::vector<Box> boxes;

  /// \brief The floor z = 0 and walls x = ±half_size_m, y = ±half_size_m (infinitely high).
  static SyntheticScene Room(double half_size_m, bool walls = true);
};

/// \brief The depth image (mm, 0 = no hit or beyond max_depth_m) Kinect `kinect` sees; Gaussian noise
/// of noise_sigma_m on the depth when > 0 (seeded by `seed`).
DepthImage RenderDepth(const SyntheticScene& scene, const KinectCalibration& kinect,
                       double max_depth_m = 8.0, double noise_sigma_m = 0.0, uint64_t seed = 1);

/// \brief `count` Kinects evenly spaced on a circle of radius_m at height_m, all looking at `target`.
Calibration RingOfKinects(int count, double radius_m, double height_m, const Eigen::Vector3d& target,
                          const Intrinsics& intrinsics = Intrinsics());

}  // namespace cylhon
