#include "calib/sphere_centre_cost.h"

#include <ceres/numeric_diff_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "core/rigid3.h"
#include "core/rng.h"

namespace cylhon {
namespace {

// Plain double evaluation, for the numeric derivative.
struct PlainCost {
  SphereCentreCost cost;
  bool operator()(const double* q, const double* t, const double* x, double* r) const {
    return cost(q, t, x, r);
  }
};

TEST(SphereCentreCost, AutodiffMatchesNumericDerivativesOverRandomPoses) {
  Rng rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto random_vector = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d centre_in_kinect = random_vector() + Eigen::Vector3d(0, 0, 3);
    // A random symmetric positive-definite square-root information.
    Eigen::Matrix3d factor;
    for (int i = 0; i < 9; ++i) factor(i / 3, i % 3) = normal(rng);
    const Eigen::Matrix3d sqrt_information =
        factor * factor.transpose() + 0.5 * Eigen::Matrix3d::Identity();
    const Eigen::Quaterniond rotation =
        Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    double q[4] = {rotation.x(), rotation.y(), rotation.z(), rotation.w()};
    Eigen::Vector3d translation = random_vector(), centre_in_world = random_vector();
    const double* parameters[3] = {q, translation.data(), centre_in_world.data()};

    std::unique_ptr<ceres::CostFunction> autodiff(
        SphereCentreCost::Create(centre_in_kinect, sqrt_information));
    ceres::NumericDiffCostFunction<PlainCost, ceres::CENTRAL, 3, 4, 3, 3> numeric(
        new PlainCost{SphereCentreCost(centre_in_kinect, sqrt_information)});
    double residual_a[3], residual_n[3];
    double jac_a[3][12], jac_n[3][12];  // [block][3 × size]
    double* jacobians_a[3] = {jac_a[0], jac_a[1], jac_a[2]};
    double* jacobians_n[3] = {jac_n[0], jac_n[1], jac_n[2]};
    ASSERT_TRUE(autodiff->Evaluate(parameters, residual_a, jacobians_a));
    ASSERT_TRUE(numeric.Evaluate(parameters, residual_n, jacobians_n));
    const int sizes[3] = {4, 3, 3};
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(residual_a[i], residual_n[i], 1e-12);
    for (int block = 0; block < 3; ++block) {
      for (int i = 0; i < 3 * sizes[block]; ++i) {
        EXPECT_NEAR(jac_a[block][i], jac_n[block][i], 1e-6 * (1 + std::abs(jac_a[block][i])))
            << "trial " << trial << " block " << block << " entry " << i;
      }
    }
    // The residual is the whitened disagreement in the Kinect's frame.
    const Rigid3 world_from_kinect(rotation, translation);
    const Eigen::Vector3d expected =
        sqrt_information * (world_from_kinect.Inverse() * centre_in_world - centre_in_kinect);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(residual_a[i], expected[i], 1e-9);
  }
}

TEST(SphereCentreCost, IsotropicWeightIsTheWorldDisagreementOverSigma) {
  // With S = I / σ the residual's norm is ‖world_from_kinect c − X‖ / σ, whatever the pose.
  Rng rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Rigid3 world_from_kinect =
        Rigid3::FromAxisAngle(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized(),
                              normal(rng), {normal(rng), normal(rng), normal(rng)});
    const Eigen::Vector3d centre_in_kinect(normal(rng), normal(rng), 3 + normal(rng));
    const Eigen::Vector3d centre_in_world(normal(rng), normal(rng), normal(rng));
    const double sigma_m = 0.001 * (1 + std::abs(normal(rng)));
    const Eigen::Quaterniond& r = world_from_kinect.rotation;
    double q[4] = {r.x(), r.y(), r.z(), r.w()};
    double residual[3];
    SphereCentreCost(centre_in_kinect, Eigen::Matrix3d::Identity() / sigma_m)(
        q, world_from_kinect.translation.data(), centre_in_world.data(), residual);
    EXPECT_NEAR(Eigen::Vector3d(residual[0], residual[1], residual[2]).norm(),
                (world_from_kinect * centre_in_kinect - centre_in_world).norm() / sigma_m, 1e-6);
  }
}

TEST(SphereCentreCost, ZeroAtTheTruePose) {
  const Rigid3 world_from_kinect =
      Rigid3::FromAxisAngle(Eigen::Vector3d(1, 2, 3).normalized(), 0.7, {1, -2, 0.5});
  const Eigen::Vector3d centre_in_world(0.3, 0.2, 1.1);
  const Eigen::Vector3d centre_in_kinect = world_from_kinect.Inverse() * centre_in_world;
  const Eigen::Quaterniond& r = world_from_kinect.rotation;
  double q[4] = {r.x(), r.y(), r.z(), r.w()};
  double residual[3];
  SphereCentreCost(centre_in_kinect, Eigen::Matrix3d::Identity())(
      q, world_from_kinect.translation.data(), centre_in_world.data(), residual);
  EXPECT_LT(Eigen::Vector3d(residual[0], residual[1], residual[2]).norm(), 1e-12);
}

}  // namespace
}  // namespace cylhon
