// A rigid transform named by its frames: `b_from_a` maps a point expressed in frame a to frame b,
//   x_in_b = b_from_a * x_in_a = rotation * x_in_a + translation.
// Composition reads right to left: c_from_a = c_from_b * b_from_a.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace cylhon {

/// \brief Rotation (unit quaternion) + translation (metres); see the frame convention above.
struct Rigid3 {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3() = default;
  Rigid3(const Eigen::Quaterniond& rotation_in, const Eigen::Vector3d& translation_in)
      : rotation(rotation_in.normalized()), translation(translation_in) {}

  /// \brief a_from_b from b_from_a.
  Rigid3 Inverse() const;
  /// \brief The 4×4 homogeneous matrix [R t; 0 1].
  Eigen::Matrix4d ToMatrix() const;
  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }

  /// \brief From a 4×4 matrix; throws cylhon::Error naming `what` when the top-left block is not a
  /// rotation (orthonormal, det +1, to 1e-6) or the last row is not (0 0 0 1).
  static Rigid3 FromMatrix(const Eigen::Matrix4d& matrix, const std::string& what);
  /// \brief Rotation about a unit axis by angle_rad, then translation.
  static Rigid3 FromAxisAngle(const Eigen::Vector3d& axis, double angle_rad,
                              const Eigen::Vector3d& translation = Eigen::Vector3d::Zero());
};

/// \brief c_from_a = c_from_b * b_from_a.
Rigid3 operator*(const Rigid3& c_from_b, const Rigid3& b_from_a);
/// \brief x_in_b = b_from_a * x_in_a.
Eigen::Vector3d operator*(const Rigid3& b_from_a, const Eigen::Vector3d& x_in_a);

/// \brief The rotation angle (degrees) of a_from_b^-1 * ..., i.e. the angle between two rotations.
double RotationDifferenceDeg(const Rigid3& first, const Rigid3& second);

}  // namespace cylhon
