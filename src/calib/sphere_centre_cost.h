// Stage A cost: one sphere detection against its position's centre in the world.
//
// Kinect i sees the sphere of position m with centre c_im (camera frame, from DetectSphere) and the
// fit's covariance Σ_im (sphere_detector.h). With world_from_kinect_i = (q_i, t_i) and the
// position's unknown world centre X_m, every Kinect that saw position m must put the centre at the
// same world point. The disagreement is measured where the detection was made, in Kinect i's frame,
// and whitened by the detection's square-root information S_im (S_imᵀ S_im = Σ_im⁻¹):
//
//   e_im = R(q_i)ᵀ (X_m − t_i) − c_im        (3-vector, metres; kinect_from_world X_m − c_im)
//   r_im = S_im e_im                         (3-vector, in standard deviations)
//
// Σ ρ(‖r_im‖²) (ρ = Huber) is then the robust maximum-likelihood fit: a far detection (depth noise
// grows as z², its pixel count falls as 1/z²) counts less than a near one, and each detection
// counts most along its best-measured directions. With S = I / σ every detection counts the same
// and ‖r‖ = ‖R c + t − X‖ / σ, the plain world-centre disagreement. Summing over X_m instead of
// pairwise differences keeps the problem linear in the number of Kinects. Jacobians: ∂e/∂t = −Rᵀ,
// ∂e/∂X = Rᵀ, ∂e/∂q through the quaternion rotation (autodiff; the quaternion lives on
// EigenQuaternionManifold).
//
// Included only by .cpp files (Ceres types stay out of the public headers).
#pragma once

#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "calib/solver_blocks.h"

namespace cylhon {

/// \brief r = S (kinect_from_world * centre_in_world − centre_in_kinect).
class SphereCentreCost {
 public:
  /// \param[in] sqrt_information S with Sᵀ S = Σ⁻¹ of the detection (1/m)
  SphereCentreCost(const Eigen::Vector3d& centre_in_kinect, const Eigen::Matrix3d& sqrt_information)
      : centre_in_kinect_(centre_in_kinect), sqrt_information_(sqrt_information) {}

  /// \brief Parameters: quaternion (x, y, z, w; Eigen order) and translation of world_from_kinect,
  /// and the position's world centre.
  template <typename T>
  bool operator()(const T* const rotation_xyzw, const T* const translation,
                  const T* const centre_in_world, T* residual_out) const {
    const Eigen::Map<const Eigen::Quaternion<T>> world_from_kinect_rotation(rotation_xyzw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> world_from_kinect_translation(translation);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> centre(centre_in_world);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> residual(residual_out);
    const Eigen::Matrix<T, 3, 1> predicted_in_kinect =
        world_from_kinect_rotation.conjugate() * (centre - world_from_kinect_translation);
    residual = sqrt_information_.cast<T>() * (predicted_in_kinect - centre_in_kinect_.cast<T>());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& centre_in_kinect,
                                     const Eigen::Matrix3d& sqrt_information) {
    return new ceres::AutoDiffCostFunction<SphereCentreCost, 3, 4, 3, 3>(
        new SphereCentreCost(centre_in_kinect, sqrt_information));
  }

 private:
  Eigen::Vector3d centre_in_kinect_;
  Eigen::Matrix3d sqrt_information_;
};

/// \brief Adds every stage A term to `problem` (Huber loss of scale `huber_scale_sigmas`), over the
/// Kinects' pose blocks and the positions' world centres.
inline void AddSphereTerms(const std::vector<SphereTerm>& terms, double huber_scale_sigmas,
                           std::vector<PoseBlocks>* poses,
                           std::vector<Eigen::Vector3d>* centres_in_world,
                           ceres::Problem* problem) {
  for (const SphereTerm& term : terms) {
    PoseBlocks& pose = (*poses)[term.kinect];
    problem->AddResidualBlock(
        SphereCentreCost::Create(term.centre_in_kinect, term.sqrt_information),
        new ceres::HuberLoss(huber_scale_sigmas), pose.rotation_xyzw, pose.translation,
        (*centres_in_world)[term.position].data());
  }
}

}  // namespace cylhon
