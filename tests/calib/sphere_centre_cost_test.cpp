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
  bool operator()(const double* q, const double* t, const double* x, double* r) const { return cost(q, t, x, r); }
};

TEST(SphereCentreCost, AutodiffMatchesNumericDerivativesOverRandomPoses) {
  Rng rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto random_vector = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d centre_in_kinect = random_vector() + Eigen::Vector3d(0, 0, 3);
    const double weight = 0.5 + std::abs(normal(rng));
    const Eigen::Quaterniond rotation = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    double q[4] = {rotation.x(), rotation.y(), rotation.z(), rotation.w()};
    Eigen::Vector3d translation = random_vector(), centre_in_world = random_vector();
    const double* parameters[3] = {q, translation.data(), centre_in_world.data()};

    std::unique_ptr<ceres::CostFunction> autodiff(SphereCentreCost::Create(centre_in_kinect, weight));
    ceres::NumericDiffCostFunction<PlainCost, ceres::CENTRAL, 3, 4, 3, 3> numeric(
        new PlainCost{SphereCentreCost(centre_in_kinect, weight)});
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
    // The residual is the weighted world-centre disagreement.
    const Rigid3 world_from_kinect(rotation, translation);
    const Eigen::Vector3d expected = weight * (world_from_kinect * centre_in_kinect - centre_in_world);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(residual_a[i], expected[i], 1e-12);
  }
}

TEST(SphereCentreCost, ZeroAtTheTruePose) {
  const Rigid3 world_from_kinect = Rigid3::FromAxisAngle(Eigen::Vector3d(1, 2, 3).normalized(), 0.7, {1, -2, 0.5});
  const Eigen::Vector3d centre_in_world(0.3, 0.2, 1.1);
  const Eigen::Vector3d centre_in_kinect = world_from_kinect.Inverse() * centre_in_world;
  const Eigen::Quaterniond& r = world_from_kinect.rotation;
  double q[4] = {r.x(), r.y(), r.z(), r.w()};
  double residual[3];
  SphereCentreCost(centre_in_kinect, 1.0)(q, world_from_kinect.translation.data(), centre_in_world.data(), residual);
  EXPECT_LT(Eigen::Vector3d(residual[0], residual[1], residual[2]).norm(), 1e-12);
}

}  // namespace
}  // namespace cylhon
