#include "core/rigid3.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace cylhon {

Rigid3 Rigid3::Inverse() const {
  const Eigen::Quaterniond inverse_rotation = rotation.conjugate();
  return Rigid3(inverse_rotation, -(inverse_rotation * translation));
}

Eigen::Matrix4d Rigid3::ToMatrix() const {
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.topLeftCorner<3, 3>() = RotationMatrix();
  matrix.topRightCorner<3, 1>() = translation;
  return matrix;
}

Rigid3 Rigid3::FromMatrix(const Eigen::Matrix4d& matrix, const std::string& what) {
  if (!matrix.allFinite()) throw Error(what + ": transform has non-finite entries");
  const Eigen::Matrix3d rotation_matrix = matrix.topLeftCorner<3, 3>();
  const double orthonormality_error =
      (rotation_matrix.transpose() * rotation_matrix - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality_error > 1e-6 || rotation_matrix.determinant() < 0) {
    std::ostringstream message;
    message << what << ": rotation block is not a rotation (|R^T R - I| = " << orthonormality_error
            << ", det = " << rotation_matrix.determinant() << "; expected orthonormal with det +1)";
    throw Error(message.str());
  }
  const Eigen::RowVector4d last_row = matrix.row(3);
  if ((last_row - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw Error(what + ": last row of the 4x4 transform must be 0 0 0 1");
  }
  return Rigid3(Eigen::Quaterniond(rotation_matrix), matrix.topRightCorner<3, 1>());
}

Rigid3 Rigid3::FromAxisAngle(const Eigen::Vector3d& axis, double angle_rad,
                             const Eigen::Vector3d& translation) {
  return Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized())), translation);
}

Rigid3 operator*(const Rigid3& c_from_b, const Rigid3& b_from_a) {
  return Rigid3(c_from_b.rotation * b_from_a.rotation,
                c_from_b.rotation * b_from_a.translation + c_from_b.translation);
}

Eigen::Vector3d operator*(const Rigid3& b_from_a, const Eigen::Vector3d& x_in_a) {
  return b_from_a.rotation * x_in_a + b_from_a.translation;
}

double RotationDifferenceDeg(const Rigid3& first, const Rigid3& second) {
  return first.rotation.angularDistance(second.rotation) * 180.0 / M_PI;
}

}  // namespace cylhon
