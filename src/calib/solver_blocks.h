// What stage A and stage B share inside the calibration (included only by src/calib/*.cpp and the
// calib tests): the poses as Ceres parameter blocks, and stage A's sphere terms as plain data.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/rigid3.h"

namespace cylhon {

/// \brief One Kinect's world_from_kinect as two parameter blocks: quaternion (x, y, z, w; Eigen's
/// storage order, for EigenQuaternionManifold) and translation.
struct PoseBlocks {
  double rotation_xyzw[4];
  double translation[3];
  explicit PoseBlocks(const Rigid3& pose) {
    const Eigen::Quaterniond q = pose.rotation.normalized();
    rotation_xyzw[0] = q.x();
    rotation_xyzw[1] = q.y();
    rotation_xyzw[2] = q.z();
    rotation_xyzw[3] = q.w();
    for (int i = 0; i < 3; ++i) translation[i] = pose.translation[i];
  }
  Rigid3 ToRigid3() const {
    return Rigid3(
        Eigen::Quaterniond(rotation_xyzw[3], rotation_xyzw[0], rotation_xyzw[1], rotation_xyzw[2]),
        Eigen::Vector3d(translation[0], translation[1], translation[2]));
  }
};

/// \brief One stage A residual (sphere_centre_cost.h): Kinect `kinect` saw position `position`.
struct SphereTerm {
  int kinect = 0;
  int position = 0;
  Eigen::Vector3d centre_in_kinect = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();  // Sᵀ S = Σ⁻¹ (1/m)
};

}  // namespace cylhon
