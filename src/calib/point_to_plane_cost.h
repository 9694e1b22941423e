// Stage B cost: a surface point Kinect i saw against the local plane Kinect j saw at the same
// place.
//
// Kinect i's local plane (scene_alignment.h) gives the point p_i (its frame); the projective match
// finds the block of Kinect j that looks at it, whose plane has unit normal n_j and passes through
// q_j (both in j's frame). With world_from_kinect_i = (R_i, t_i) and world_from_kinect_j =
// (R_j, t_j) (rotations as quaternions), the two must agree on the surface:
//
//   r = n_jᵀ (R_jᵀ (R_i p_i + t_i − t_j) − q_j) / σ        (scalar, in standard deviations)
//
// i.e. the signed distance, along j's normal, of p_i taken into Kinect j's frame through the world.
// σ² = σ_i² + σ_j²: i's plane's uncertainty at p_i plus j's plane's uncertainty where p_i lands on
// it (both from their inverse-depth fits). A plane, not j's nearest point: the two Kinects sample
// the surface at different places, and only the distance across it is measured. Both poses are free
// (the gauge is stage A's: Kinect 1 held constant); the robust loss and the re-matching in an outer
// loop are the caller's. Jacobians by autodiff; quaternions on EigenQuaternionManifold.
//
// Included only by .cpp files (Ceres types stay out of the public headers).
#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cylhon {

/// \brief r = n_jᵀ (kinect_j_from_world * world_from_kinect_i * p_i − q_j) / σ.
class PointToPlaneCost {
 public:
  PointToPlaneCost(const Eigen::Vector3d& point_in_kinect_i,
                   const Eigen::Vector3d& plane_point_in_kinect_j,
                   const Eigen::Vector3d& plane_normal_in_kinect_j, double sigma_m)
      : point_in_kinect_i_(point_in_kinect_i),
        plane_point_in_kinect_j_(plane_point_in_kinect_j),
        plane_normal_in_kinect_j_(plane_normal_in_kinect_j),
        inverse_sigma_(1.0 / sigma_m) {}

  /// \brief Parameters: world_from_kinect_i (quaternion x, y, z, w; translation), then
  /// world_from_kinect_j (the same).
  template <typename T>
  bool operator()(const T* const rotation_i_xyzw, const T* const translation_i,
                  const T* const rotation_j_xyzw, const T* const translation_j, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> world_from_i_rotation(rotation_i_xyzw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> world_from_i_translation(translation_i);
    const Eigen::Map<const Eigen::Quaternion<T>> world_from_j_rotation(rotation_j_xyzw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> world_from_j_translation(translation_j);
    const Eigen::Matrix<T, 3, 1> point_in_world =
        world_from_i_rotation * point_in_kinect_i_.cast<T>() + world_from_i_translation;
    const Eigen::Matrix<T, 3, 1> point_in_kinect_j =
        world_from_j_rotation.conjugate() * (point_in_world - world_from_j_translation);
    residual[0] = T(inverse_sigma_) * plane_normal_in_kinect_j_.cast<T>().dot(
                                          point_in_kinect_j - plane_point_in_kinect_j_.cast<T>());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& point_in_kinect_i,
                                     const Eigen::Vector3d& plane_point_in_kinect_j,
                                     const Eigen::Vector3d& plane_normal_in_kinect_j,
                                     double sigma_m) {
    return new ceres::AutoDiffCostFunction<PointToPlaneCost, 1, 4, 3, 4, 3>(new PointToPlaneCost(
        point_in_kinect_i, plane_point_in_kinect_j, plane_normal_in_kinect_j, sigma_m));
  }

 private:
  Eigen::Vector3d point_in_kinect_i_;
  Eigen::Vector3d plane_point_in_kinect_j_;
  Eigen::Vector3d plane_normal_in_kinect_j_;
  double inverse_sigma_;
};

}  // namespace cylhon
