#include "calib/point_to_plane_cost.h"

#include <ceres/numeric_diff_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "core/rigid3.h"
#include "core/rng.h"

namespace cylhon {
namespace {

struct PlainCost {
  PointToPlaneCost cost;
  bool operator()(const double* qi, const double* ti, const double* qj, const double* tj,
                  double* r) const {
    return cost(qi, ti, qj, tj, r);
  }
};

Rigid3 RandomPose(Rng* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Rigid3::FromAxisAngle(
      Eigen::Vector3d(normal(*rng), normal(*rng), normal(*rng)).normalized(), normal(*rng),
      {normal(*rng), normal(*rng), normal(*rng)});
}

TEST(PointToPlaneCost, IsTheSignedDistanceOverSigmaWithMatchingDerivatives) {
  Rng rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Rigid3 world_from_i = RandomPose(&rng), world_from_j = RandomPose(&rng);
    const Eigen::Vector3d point_in_i(normal(rng), normal(rng), 3 + normal(rng));
    const Eigen::Vector3d plane_point_in_j(normal(rng), normal(rng), 3 + normal(rng));
    const Eigen::Vector3d plane_normal_in_j =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double sigma_m = 0.001 * (1 + std::abs(normal(rng)));
    double qi[4] = {world_from_i.rotation.x(), world_from_i.rotation.y(), world_from_i.rotation.z(),
                    world_from_i.rotation.w()};
    double qj[4] = {world_from_j.rotation.x(), world_from_j.rotation.y(), world_from_j.rotation.z(),
                    world_from_j.rotation.w()};
    Eigen::Vector3d ti = world_from_i.translation, tj = world_from_j.translation;
    const double* parameters[4] = {qi, ti.data(), qj, tj.data()};
    std::unique_ptr<ceres::CostFunction> autodiff(
        PointToPlaneCost::Create(point_in_i, plane_point_in_j, plane_normal_in_j, sigma_m));
    ceres::NumericDiffCostFunction<PlainCost, ceres::CENTRAL, 1, 4, 3, 4, 3> numeric(
        new PlainCost{PointToPlaneCost(point_in_i, plane_point_in_j, plane_normal_in_j, sigma_m)});
    double residual_a, residual_n;
    double jac_a[4][4], jac_n[4][4];
    double* jacobians_a[4] = {jac_a[0], jac_a[1], jac_a[2], jac_a[3]};
    double* jacobians_n[4] = {jac_n[0], jac_n[1], jac_n[2], jac_n[3]};
    ASSERT_TRUE(autodiff->Evaluate(parameters, &residual_a, jacobians_a));
    ASSERT_TRUE(numeric.Evaluate(parameters, &residual_n, jacobians_n));
    const int sizes[4] = {4, 3, 4, 3};
    for (int block = 0; block < 4; ++block) {
      for (int i = 0; i < sizes[block]; ++i) {
        EXPECT_NEAR(jac_a[block][i], jac_n[block][i], 1e-5 * (1 + std::abs(jac_a[block][i])))
            << "trial " << trial << " block " << block << " entry " << i;
      }
    }
    const Eigen::Vector3d point_in_j = world_from_j.Inverse() * (world_from_i * point_in_i);
    EXPECT_NEAR(residual_a, plane_normal_in_j.dot(point_in_j - plane_point_in_j) / sigma_m, 1e-6);
  }
}

TEST(PointToPlaneCost, ZeroForAPointOnThePlaneAndBlindAlongIt) {
  Rng rng(12);
  const Rigid3 world_from_i = RandomPose(&rng), world_from_j = RandomPose(&rng);
  const Eigen::Vector3d plane_point_in_j(0.2, -0.1, 2.5);
  const Eigen::Vector3d plane_normal_in_j = Eigen::Vector3d(0.1, -0.3, -1.0).normalized();
  const Eigen::Vector3d along_plane =
      plane_normal_in_j.cross(Eigen::Vector3d::UnitX()).normalized();
  double qi[4] = {world_from_i.rotation.x(), world_from_i.rotation.y(), world_from_i.rotation.z(),
                  world_from_i.rotation.w()};
  double qj[4] = {world_from_j.rotation.x(), world_from_j.rotation.y(), world_from_j.rotation.z(),
                  world_from_j.rotation.w()};
  for (double slide_m : {0.0, 0.05, -0.3}) {
    // A point of the plane, expressed in Kinect i's frame.
    const Eigen::Vector3d point_in_j = plane_point_in_j + slide_m * along_plane;
    const Eigen::Vector3d point_in_i = world_from_i.Inverse() * (world_from_j * point_in_j);
    double residual = 1;
    PointToPlaneCost(point_in_i, plane_point_in_j, plane_normal_in_j, 0.002)(
        qi, world_from_i.translation.data(), qj, world_from_j.translation.data(), &residual);
    EXPECT_NEAR(residual, 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace cylhon
