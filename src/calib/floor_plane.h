// The floor in one Kinect's depth image: RANSAC over planes whose normal is close to the world's up
// direction of a coarse pose and that lie near world z = 0, then a least-squares (PCA) refit. Used
// to fix the calibration's gauge: the refined world keeps the floor at z = 0 with z up.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/rigid3.h"

namespace cylhon {

/// \brief How to look for the floor.
struct FloorFitOptions {
  double max_tilt_deg = 10.0;           // normal within this of the coarse pose's up direction
  double max_offset_m = 0.5;            // plane within this of the coarse world's z = 0
  int ransac_iterations = 300;          // plane hypotheses
  int pixel_stride = 4;                 // use every n-th pixel in u and v
  double inlier_threshold_m = 0.01;     // point-to-plane distance of an inlier, at least this ...
  double depth_noise_coeff = 1.425e-3;  // ... and 3 sigma_z = 3 · coeff · z²
  int min_inliers = 200;                // fewer: no floor
};

/// \brief The floor plane in the Kinect's frame: normal_in_kinect · x + offset_m = 0, normal
/// pointing up.
struct FloorFit {
  bool found = false;
  Eigen::Vector3d normal_in_kinect = Eigen::Vector3d::Zero();
  double offset_m = 0;
  int inlier_count = 0;
  double rms_m = 0;
};

/// \brief Fits the floor in a depth image (mm) given the Kinect's coarse pose.
FloorFit FitFloor(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                  const Rigid3& coarse_world_from_kinect, const FloorFitOptions& options,
                  uint64_t seed);

/// \brief new_world_from_world: the smallest rotation taking the floor's world normal to +z, then
/// the shift putting the floor at z = 0 (x, y and the heading are left as the coarse world has
/// them).
Rigid3 LevelWorldOnFloor(const FloorFit& floor, const Rigid3& world_from_kinect);

}  // namespace cylhon
