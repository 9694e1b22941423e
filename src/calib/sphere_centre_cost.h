// Stage A cost: one sphere detection against its position's centre in the world.
//
// Kinect i sees the sphere of position m with centre c_im (camera frame, from DetectSphere). With
// world_from_kinect_i = (q_i, t_i) and the position's unknown world centre X_m, every Kinect that saw
// position m must put the centre at the same world point:
//
//   r_im = R(q_i) c_im + t_i − X_m            (3-vector, metres)
//
// Summing ρ(‖r_im‖²) over all detections (ρ = Huber) is equivalent to the pairwise form
// world_from_kinect_i c_im − world_from_kinect_j c_jm (X_m is the observations' robust mean) but
// grows linearly with the number of Kinects. Jacobians: ∂r/∂t = I, ∂r/∂X = −I, ∂r/∂q through the
// quaternion rotation (autodiff; the quaternion lives on EigenQuaternionManifold).
//
// Included only by .cpp files (Ceres types stay out of the public headers).
#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cylhon {

/// \brief r = world_from_kinect * centre_in_kinect − centre_in_world, scaled by `weight`.
class SphereCentreCost {
 public:
  SphereCentreCost(const Eigen::Vector3d& centre_in_kinect, double weight)
      : centre_in_kinect_(centre_in_kinect), weight_(weight) {}

  /// \brief Parameters: quaternion (x, y, z, w; Eigen order) and translation of world_from_kinect,
  /// and the position's world centre.
  template <typename T>
  bool operator()(const T* const rotation_xyzw, const T* const translation, const T* const centre_in_world,
                  T* residual_out) const {
    const Eigen::Map<const Eigen::Quaternion<T>> world_from_kinect_rotation(rotation_xyzw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> world_from_kinect_translation(translation);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> centre(centre_in_world);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> residual(residual_out);
    residual = T(weight_) * (world_from_kinect_rotation * centre_in_kinect_.cast<T>() +
                             world_from_kinect_translation - centre);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& centre_in_kinect, double weight = 1.0) {
    return new ceres::AutoDiffCostFunction<SphereCentreCost, 3, 4, 3, 3>(
        new SphereCentreCost(centre_in_kinect, weight));
  }

 private:
  Eigen::Vector3d centre_in_kinect_;
  double weight_;
};

}  // namespace cylhon
