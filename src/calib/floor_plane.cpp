#include "calib/floor_plane.h"

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Threshold(const FloorFitOptions& options, double z_m) {
  return std::max(options.inlier_threshold_m, 3.0 * options.depth_noise_coeff * z_m * z_m);
}

}  // namespace

FloorFit FitFloor(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                  const Rigid3& coarse_world_from_kinect, const FloorFitOptions& options,
                  uint64_t seed) {
  CYLHON_CHECK(depth_mm.size() == static_cast<size_t>(intrinsics.width) * intrinsics.height);
  std::vector<Eigen::Vector3d> points_in_kinect;
  for (int v = 0; v < intrinsics.height; v += options.pixel_stride) {
    for (int u = 0; u < intrinsics.width; u += options.pixel_stride) {
      const uint16_t reading = depth_mm[static_cast<size_t>(v) * intrinsics.width + u];
      if (reading != 0) points_in_kinect.push_back(intrinsics.BackProject(u, v, reading * 1e-3));
    }
  }
  FloorFit best;
  if (static_cast<int>(points_in_kinect.size()) < options.min_inliers) return best;
  const Eigen::Vector3d up_in_kinect =
      coarse_world_from_kinect.rotation.conjugate() * Eigen::Vector3d::UnitZ();
  const double min_cos = std::cos(options.max_tilt_deg * kPi / 180.0);
  auto count_inliers = [&](const Eigen::Vector3d& normal, double offset,
                           std::vector<int>* inliers) {
    int count = 0;
    for (int i = 0; i < static_cast<int>(points_in_kinect.size()); ++i) {
      const Eigen::Vector3d& point = points_in_kinect[i];
      if (std::abs(normal.dot(point) + offset) < Threshold(options, point.z())) {
        ++count;
        if (inliers != nullptr) inliers->push_back(i);
      }
    }
    return count;
  };

  Rng rng(seed);
  std::uniform_int_distribution<size_t> pick(0, points_in_kinect.size() - 1);
  Eigen::Vector3d best_normal = Eigen::Vector3d::Zero();
  double best_offset = 0;
  int best_count = 0;
  for (int iteration = 0; iteration < options.ransac_iterations; ++iteration) {
    const Eigen::Vector3d& a = points_in_kinect[pick(rng)];
    const Eigen::Vector3d& b = points_in_kinect[pick(rng)];
    const Eigen::Vector3d& c = points_in_kinect[pick(rng)];
    Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-9) continue;
    normal.normalize();
    if (normal.dot(up_in_kinect) < 0) normal = -normal;
    if (normal.dot(up_in_kinect) < min_cos) continue;
    const Eigen::Vector3d centroid_in_world = coarse_world_from_kinect * ((a + b + c) / 3.0);
    if (std::abs(centroid_in_world.z()) > options.max_offset_m) continue;
    const double offset = -normal.dot(a);
    const int count = count_inliers(normal, offset, nullptr);
    if (count > best_count) {
      best_count = count;
      best_normal = normal;
      best_offset = offset;
    }
  }
  if (best_count < options.min_inliers) return best;

  // Weighted least squares: the plane through the inliers' weighted centroid, normal to their
  // smallest spread; weights 1 / sigma_z² and a band narrowing to 2 sigma_z (at most 3 inlier
  // thresholds), so that far, noisy readings and the foot of the walls do not tilt it.
  for (int round = 0; round < 5; ++round) {
    const double band = round == 0 ? 1.0 : 2.0 / 3.0;
    std::vector<int> inliers;
    std::vector<double> weights;
    double weight_sum = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i = 0; i < static_cast<int>(points_in_kinect.size()); ++i) {
      const Eigen::Vector3d& point = points_in_kinect[i];
      // Capped: far readings are too noisy to tell the floor from the foot of a wall.
      const double threshold =
          std::min(3.0 * options.inlier_threshold_m, band * Threshold(options, point.z()));
      if (std::abs(best_normal.dot(point) + best_offset) >= threshold) continue;
      const double weight = 1.0 / (threshold * threshold);
      inliers.push_back(i);
      weights.push_back(weight);
      weight_sum += weight;
      centroid += weight * point;
    }
    if (static_cast<int>(inliers.size()) < options.min_inliers) return best;
    centroid /= weight_sum;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (size_t j = 0; j < inliers.size(); ++j) {
      const Eigen::Vector3d offset = points_in_kinect[inliers[j]] - centroid;
      scatter += weights[j] * offset * offset.transpose();
    }
    Eigen::Vector3d normal =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
    if (normal.dot(up_in_kinect) < 0) normal = -normal;
    best_normal = normal;
    best_offset = -normal.dot(centroid);
  }
  std::vector<int> inliers;
  best.inlier_count = count_inliers(best_normal, best_offset, &inliers);
  double sum_sq = 0;
  for (int i : inliers) sum_sq += std::pow(best_normal.dot(points_in_kinect[i]) + best_offset, 2);
  best.rms_m = inliers.empty() ? 0.0 : std::sqrt(sum_sq / inliers.size());
  best.found = best.inlier_count >= options.min_inliers;
  best.normal_in_kinect = best_normal;
  best.offset_m = best_offset;
  return best;
}

Rigid3 LevelWorldOnFloor(const FloorFit& floor, const Rigid3& world_from_kinect) {
  CYLHON_CHECK(floor.found);
  // The plane in the coarse world: n_w · x_w + d_w = 0, with x_k = kinect_from_world x_w.
  const Eigen::Vector3d normal_in_world = world_from_kinect.rotation * floor.normal_in_kinect;
  const double offset_in_world =
      floor.offset_m - normal_in_world.dot(world_from_kinect.translation);
  const Eigen::Quaterniond level =
      Eigen::Quaterniond::FromTwoVectors(normal_in_world, Eigen::Vector3d::UnitZ());
  // A floor point x_w has (level x_w)_z = n_w · x_w = −d_w, so shifting z by d_w puts it at 0.
  return Rigid3(level, Eigen::Vector3d(0, 0, offset_in_world));
}

}  // namespace cylhon
