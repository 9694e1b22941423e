// Property tests over random inputs (Sophus style): the group laws of Rigid3 and the camera model.
#include "core/rigid3.h"

#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

Rigid3 RandomRigid(Rng& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Quaterniond rotation(normal(rng), normal(rng), normal(rng), normal(rng));
  return Rigid3(rotation.normalized(), Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
}

Eigen::Vector3d RandomPoint(Rng& rng) {
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  return {uniform(rng), uniform(rng), uniform(rng)};
}

TEST(Rigid3, InverseComposesToIdentity) {
  Rng rng(SeedFor(1, "inverse"));
  for (int trial = 0; trial < 200; ++trial) {
    const Rigid3 b_from_a = RandomRigid(rng);
    const Rigid3 identity = b_from_a.Inverse() * b_from_a;
    EXPECT_LT(identity.translation.norm(), 1e-12);
    EXPECT_LT(RotationDifferenceDeg(identity, Rigid3()), 1e-9);
    const Eigen::Vector3d x_in_a = RandomPoint(rng);
    EXPECT_LT((b_from_a.Inverse() * (b_from_a * x_in_a) - x_in_a).norm(), 1e-12);
  }
}

TEST(Rigid3, CompositionActsLikeApplyingInTurn) {
  Rng rng(SeedFor(1, "compose"));
  for (int trial = 0; trial < 200; ++trial) {
    const Rigid3 b_from_a = RandomRigid(rng), c_from_b = RandomRigid(rng), d_from_c = RandomRigid(rng);
    const Eigen::Vector3d x_in_a = RandomPoint(rng);
    EXPECT_LT(((c_from_b * b_from_a) * x_in_a - c_from_b * (b_from_a * x_in_a)).norm(), 1e-12);
    // Associativity.
    const Rigid3 left = (d_from_c * c_from_b) * b_from_a, right = d_from_c * (c_from_b * b_from_a);
    EXPECT_LT((left.translation - right.translation).norm(), 1e-12);
    EXPECT_LT(RotationDifferenceDeg(left, right), 1e-9);
  }
}

TEST(Rigid3, MatrixRoundTripAndValidation) {
  Rng rng(SeedFor(1, "matrix"));
  for (int trial = 0; trial < 100; ++trial) {
    const Rigid3 b_from_a = RandomRigid(rng);
    const Rigid3 back = Rigid3::FromMatrix(b_from_a.ToMatrix(), "test");
    EXPECT_LT((back.ToMatrix() - b_from_a.ToMatrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
  Eigen::Matrix4d scaled = Eigen::Matrix4d::Identity();
  scaled(0, 0) = 1.1;
  EXPECT_THROW(Rigid3::FromMatrix(scaled, "kinect2.world_from_kinect"), Error);
  Eigen::Matrix4d reflection = Eigen::Matrix4d::Identity();
  reflection(2, 2) = -1;
  try {
    Rigid3::FromMatrix(reflection, "kinect2.world_from_kinect");
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("kinect2.world_from_kinect"), std::string::npos);
  }
}

TEST(Camera, ProjectInvertsBackProject) {
  Rng rng(SeedFor(1, "camera"));
  std::uniform_real_distribution<double> u(0, 639), v(0, 479), z(0.5, 6.0), f(400, 700);
  for (int trial = 0; trial < 500; ++trial) {
    Intrinsics intrinsics;
    intrinsics.fx = f(rng);
    intrinsics.fy = f(rng);
    const double pixel_u = u(rng), pixel_v = v(rng), depth = z(rng);
    const Eigen::Vector3d point = intrinsics.BackProject(pixel_u, pixel_v, depth);
    EXPECT_NEAR(point.z(), depth, 1e-12);
    const Eigen::Vector2d pixel = intrinsics.Project(point);
    EXPECT_NEAR(pixel.x(), pixel_u, 1e-9);
    EXPECT_NEAR(pixel.y(), pixel_v, 1e-9);
    // eq. 2 through K equals Project.
    const Eigen::Vector3d homogeneous = intrinsics.K() * (point / point.z());
    EXPECT_NEAR(homogeneous.x(), pixel_u, 1e-9);
  }
}

TEST(Camera, DisparityModelRoundTripsAndMatchesBurrus) {
  const DisparityModel model;
  for (double d = 300; d < 1050; d += 7.3) {
    EXPECT_NEAR(model.DisparityFromDepth(model.DepthFromDisparity(d)), d, 1e-9);
  }
  // Burrus: raw disparity 600 is about 0.79 m, and depth grows with disparity over the valid range.
  EXPECT_NEAR(model.DepthFromDisparity(600), 1.0 / (-0.0030711016 * 600 + 3.3309495161), 1e-12);
  EXPECT_GT(model.DepthFromDisparity(1000), model.DepthFromDisparity(600));
}

TEST(Rng, StableHashIsStableAndSeedsDiffer) {
  EXPECT_EQ(StableHash("s001/0003", 7), StableHash("s001/0003", 7));
  EXPECT_NE(SeedFor(1, "s001/0003"), SeedFor(2, "s001/0003"));
  EXPECT_NE(SeedFor(1, "s001/0003"), SeedFor(1, "s001/0004"));
}

}  // namespace
}  // namespace cylhon
