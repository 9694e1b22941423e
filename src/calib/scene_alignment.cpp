#include "calib/scene_alignment.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/error.h"

namespace cylhon {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

std::string SceneAlignmentOptions::Check() const {
  if (block_px < 3) return "block_px must be at least 3";
  if (!(min_valid_fraction > 0 && min_valid_fraction <= 1))
    return "min_valid_fraction must be in (0, 1]";
  if (!(max_plane_rms_sigmas > 0)) return "max_plane_rms_sigmas must be positive";
  if (!(min_depth_m < max_depth_m)) return "min_depth_m must be below max_depth_m";
  if (!(max_distance_m > 0)) return "max_distance_m must be positive";
  if (!(max_normal_angle_deg > 0 && max_normal_angle_deg < 90))
    return "max_normal_angle_deg must be in (0, 90)";
  if (!(lateral_noise_px >= 0)) return "lateral_noise_px must not be negative";
  return "";
}

double ScenePlanes::DistanceVariance(size_t block, const Eigen::Vector3d& point_in_kinect) const {
  return point_in_kinect.dot(inverse_depth_covariances[block] * point_in_kinect) /
         inverse_depth_planes[block].squaredNorm();
}

int ScenePlanes::ValidCount() const {
  int count = 0;
  for (char is_valid : valid) count += is_valid ? 1 : 0;
  return count;
}

ScenePlanes FitScenePlanes(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                           const SceneAlignmentOptions& options) {
  CYLHON_CHECK(options.Check().empty());
  CYLHON_CHECK(depth_mm.size() == static_cast<size_t>(intrinsics.width) * intrinsics.height);
  ScenePlanes planes;
  planes.block_px = options.block_px;
  planes.blocks_wide = intrinsics.width / options.block_px;
  planes.blocks_high = intrinsics.height / options.block_px;
  const size_t blocks = static_cast<size_t>(planes.blocks_wide) * planes.blocks_high;
  planes.valid.assign(blocks, 0);
  planes.centroids_in_kinect.assign(blocks, Eigen::Vector3d::Zero());
  planes.normals_in_kinect.assign(blocks, Eigen::Vector3d::Zero());
  planes.sigmas_m.assign(blocks, 0.0);
  planes.inverse_depth_planes.assign(blocks, Eigen::Vector3d::Zero());
  planes.inverse_depth_covariances.assign(blocks, Eigen::Matrix3d::Zero());
  const int pixels_per_block = options.block_px * options.block_px;
  // Noise of w = 1/z: σ_z = coeff z² makes σ_w = coeff, whatever the depth (plus the 1 mm rounding,
  // 1e-3 / √12 / z²); lateral noise: σ of x and y.
  const double lateral_sigma = options.lateral_noise_px / intrinsics.fx;
  std::vector<Eigen::Vector3d> rays;  // (x, y, 1) of each reading
  std::vector<double> inverse_depths;
  for (int block_y = 0; block_y < planes.blocks_high; ++block_y) {
    for (int block_x = 0; block_x < planes.blocks_wide; ++block_x) {
      rays.clear();
      inverse_depths.clear();
      double rounding_variance = 0;
      for (int v = block_y * options.block_px; v < (block_y + 1) * options.block_px; ++v) {
        for (int u = block_x * options.block_px; u < (block_x + 1) * options.block_px; ++u) {
          const uint16_t reading = depth_mm[static_cast<size_t>(v) * intrinsics.width + u];
          const double z_m = reading * 1e-3;
          if (reading == 0 || z_m < options.min_depth_m || z_m > options.max_depth_m) continue;
          rays.push_back(intrinsics.Ray(u, v));  // eq. 3 at z = 1
          inverse_depths.push_back(1.0 / z_m);
          rounding_variance += 1e-6 / 12.0 / std::pow(z_m, 4);
        }
      }
      const size_t count = rays.size();
      if (count < options.min_valid_fraction * pixels_per_block || count < 6) continue;
      rounding_variance /= static_cast<double>(count);
      Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
      Eigen::Vector3d right_side = Eigen::Vector3d::Zero();
      for (size_t i = 0; i < count; ++i) {
        normal_matrix += rays[i] * rays[i].transpose();
        right_side += rays[i] * inverse_depths[i];
      }
      // Errors in variables: E[x xᵀ] over noisy x, y holds N σ_lat² on the x and y diagonal too
      // much.
      normal_matrix(0, 0) -= count * lateral_sigma * lateral_sigma;
      normal_matrix(1, 1) -= count * lateral_sigma * lateral_sigma;
      const Eigen::LDLT<Eigen::Matrix3d> solver(normal_matrix);
      if (solver.info() != Eigen::Success || !(solver.vectorD().minCoeff() > 0)) continue;
      const Eigen::Vector3d plane = solver.solve(right_side);  // θ: θ · (x, y, 1) = 1/z
      if (!plane.allFinite() || !(plane.norm() > 0)) continue;
      // A plane when the readings scatter about it as much as their noise says, no more (an edge,
      // a depth discontinuity or a curved surface scatter more).
      const double lateral_variance = lateral_sigma * lateral_sigma * plane.head<2>().squaredNorm();
      const double expected_variance =
          std::pow(options.depth_noise_coeff, 2) + rounding_variance + lateral_variance;
      double sum_sq = 0;
      for (size_t i = 0; i < count; ++i)
        sum_sq += std::pow(inverse_depths[i] - plane.dot(rays[i]), 2);
      if (sum_sq >
          options.max_plane_rms_sigmas * options.max_plane_rms_sigmas * expected_variance * count)
        continue;
      const Eigen::Vector3d mean_ray = [&] {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const auto& ray : rays) sum += ray;
        return Eigen::Vector3d(sum / static_cast<double>(count));
      }();
      const double mean_ray_inverse_depth = plane.dot(mean_ray);
      if (!(mean_ray_inverse_depth > 0)) continue;
      const size_t block = static_cast<size_t>(block_y) * planes.blocks_wide + block_x;
      planes.valid[block] = 1;
      planes.inverse_depth_planes[block] = plane;
      planes.inverse_depth_covariances[block] =
          expected_variance * solver.solve(Eigen::Matrix3d::Identity());
      planes.centroids_in_kinect[block] = mean_ray / mean_ray_inverse_depth;  // on the plane
      planes.normals_in_kinect[block] = -plane.normalized();  // θ·p = 1 > 0: θ points away
      planes.sigmas_m[block] =
          std::sqrt(planes.DistanceVariance(block, planes.centroids_in_kinect[block]));
    }
  }
  return planes;
}

std::vector<SceneMatch> MatchScene(const std::vector<ScenePlanes>& views,
                                   const std::vector<Intrinsics>& intrinsics,
                                   const std::vector<Rigid3>& world_from_kinect,
                                   const SceneAlignmentOptions& options) {
  CYLHON_CHECK(views.size() == intrinsics.size() && views.size() == world_from_kinect.size());
  const double min_cos = std::cos(options.max_normal_angle_deg * kPi / 180.0);
  std::vector<SceneMatch> matches;
  for (size_t j = 0; j < views.size(); ++j) {
    const Rigid3 kinect_j_from_world = world_from_kinect[j].Inverse();
    const ScenePlanes& target = views[j];
    for (size_t i = 0; i < views.size(); ++i) {
      if (i == j) continue;
      const Rigid3 kinect_j_from_kinect_i = kinect_j_from_world * world_from_kinect[i];
      const ScenePlanes& source = views[i];
      for (size_t block = 0; block < source.valid.size(); ++block) {
        if (!source.valid[block]) continue;
        const Eigen::Vector3d point_in_j =
            kinect_j_from_kinect_i * source.centroids_in_kinect[block];
        if (point_in_j.z() < options.min_depth_m) continue;
        const Eigen::Vector2d pixel = intrinsics[j].Project(point_in_j);
        const int block_x = static_cast<int>(std::floor(pixel.x() / target.block_px));
        const int block_y = static_cast<int>(std::floor(pixel.y() / target.block_px));
        if (block_x < 0 || block_y < 0 || block_x >= target.blocks_wide ||
            block_y >= target.blocks_high)
          continue;
        const size_t target_block = static_cast<size_t>(block_y) * target.blocks_wide + block_x;
        if (!target.valid[target_block]) continue;
        const Eigen::Vector3d& plane_normal = target.normals_in_kinect[target_block];
        const Eigen::Vector3d normal_in_j =
            kinect_j_from_kinect_i.rotation * source.normals_in_kinect[block];
        if (normal_in_j.dot(plane_normal) < min_cos) continue;
        const Eigen::Vector3d offset = point_in_j - target.centroids_in_kinect[target_block];
        if (std::abs(plane_normal.dot(offset)) > options.max_distance_m) continue;
        // Along the plane, within about a block of the centroid (the block may be part-filled).
        const double block_m = target.block_px * point_in_j.z() / intrinsics[j].fx;
        if ((offset - plane_normal.dot(offset) * plane_normal).norm() > 1.5 * block_m) continue;
        SceneMatch match;
        match.kinect_i = static_cast<int>(i);
        match.kinect_j = static_cast<int>(j);
        match.point_in_kinect_i = source.centroids_in_kinect[block];
        match.plane_point_in_kinect_j = target.centroids_in_kinect[target_block];
        match.plane_normal_in_kinect_j = plane_normal;
        // Both planes' uncertainties where the distance is measured: the source's at its centroid,
        // the target's at the source centroid's place on it.
        match.sigma_m = std::sqrt(source.sigmas_m[block] * source.sigmas_m[block] +
                                  target.DistanceVariance(target_block, point_in_j));
        matches.push_back(match);
      }
    }
  }
  return matches;
}

double MatchDistance(const SceneMatch& match, const std::vector<Rigid3>& world_from_kinect) {
  const Eigen::Vector3d point_in_j = world_from_kinect[match.kinect_j].Inverse() *
                                     (world_from_kinect[match.kinect_i] * match.point_in_kinect_i);
  return match.plane_normal_in_kinect_j.dot(point_in_j - match.plane_point_in_kinect_j);
}

}  // namespace cylhon
