#include "calib/synthetic_target.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"

namespace cylhon {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool SeesWhole(const KinectCalibration& kinect, const Eigen::Vector3d& centre_in_world,
               double radius_m) {
  const Eigen::Vector3d centre_in_kinect = kinect.world_from_kinect.Inverse() * centre_in_world;
  if (centre_in_kinect.z() < 1.0) return false;
  const double margin_px = 1.3 * radius_m * kinect.intrinsics.fx / centre_in_kinect.z() + 5.0;
  const Eigen::Vector2d pixel = kinect.intrinsics.Project(centre_in_kinect);
  return pixel.x() > margin_px && pixel.y() > margin_px &&
         pixel.x() < kinect.intrinsics.width - margin_px &&
         pixel.y() < kinect.intrinsics.height - margin_px;
}

}  // namespace

Rigid3 LookAtPose(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  const Eigen::Vector3d forward = (target - position).normalized();                    // camera z
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();  // camera x
  const Eigen::Vector3d down = forward.cross(right);                                   // camera y
  Eigen::Matrix3d rotation;
  rotation << right, down, forward;
  return Rigid3(Eigen::Quaterniond(rotation), position);
}

SyntheticRig MakeRingRig(int kinect_count, int positions, double ring_radius_m,
                         double sphere_radius_m, uint64_t seed) {
  CYLHON_CHECK(kinect_count >= 1 && positions >= 0);
  SyntheticRig rig;
  for (int k = 0; k < kinect_count; ++k) {
    const double azimuth_rad = 2.0 * kPi * k / kinect_count + 0.3;
    KinectCalibration kinect;
    kinect.world_from_kinect = LookAtPose(
        {ring_radius_m * std::cos(azimuth_rad), ring_radius_m * std::sin(azimuth_rad), 1.8},
        {0, 0, 0.9});
    rig.truth.kinects.push_back(kinect);
  }
  rig.truth.provenance = "synthetic ring rig";
  Rng rng(seed);
  std::uniform_real_distribution<double> horizontal(-0.9, 0.9), height(0.35, 1.6);
  for (int attempt = 0; static_cast<int>(rig.sphere_centres_in_world.size()) < positions;
       ++attempt) {
    CYLHON_CHECK(attempt < 100000);
    const Eigen::Vector3d centre(horizontal(rng), horizontal(rng), height(rng));
    bool seen_by_all = centre.head<2>().norm() < 0.9;
    // Positions at least three radii apart, as an operator moves the target between captures.
    for (const auto& other : rig.sphere_centres_in_world) {
      seen_by_all = seen_by_all && (other - centre).norm() > 3.0 * sphere_radius_m;
    }
    for (const auto& kinect : rig.truth.kinects)
      seen_by_all = seen_by_all && SeesWhole(kinect, centre, sphere_radius_m);
    if (seen_by_all) rig.sphere_centres_in_world.push_back(centre);
  }
  return rig;
}

std::vector<uint16_t> RenderTargetDepth(const Intrinsics& intrinsics,
                                        const Rigid3& world_from_kinect,
                                        const Eigen::Vector3d* sphere_in_world,
                                        const SyntheticSceneOptions& options, Rng* rng) {
  const Eigen::Matrix3d rotation = world_from_kinect.RotationMatrix();
  const Eigen::Vector3d origin = world_from_kinect.translation;
  const DisparityModel disparity_model;
  std::normal_distribution<double> unit_normal(0.0, 1.0);
  // sigma_z = |dz/dd| sigma_d = |c1| z² sigma_d (eq. 1), so sigma_d = coeff / |c1|.
  const double disparity_sigma = options.noise_coeff / std::abs(disparity_model.c1);
  std::vector<uint16_t> depth_mm(static_cast<size_t>(intrinsics.width) * intrinsics.height, 0);
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      // The ray has unit camera-z, so its parameter at a hit is the depth z.
      double ray_u = u, ray_v = v;
      if (options.noise && options.lateral_sigma_px > 0) {
        ray_u += options.lateral_sigma_px * unit_normal(*rng);
        ray_v += options.lateral_sigma_px * unit_normal(*rng);
      }
      const Eigen::Vector3d direction = rotation * intrinsics.Ray(ray_u, ray_v);
      double z_m = std::numeric_limits<double>::infinity();
      auto plane_hit = [&](int axis, double value) {
        if (std::abs(direction[axis]) < 1e-12) return;
        const double s = (value - origin[axis]) / direction[axis];
        if (s > 0) z_m = std::min(z_m, s);
      };
      plane_hit(2, 0.0);
      if (options.walls) {
        for (int axis = 0; axis < 2; ++axis) {
          plane_hit(axis, options.room_half_size_m);
          plane_hit(axis, -options.room_half_size_m);
        }
      }
      if (sphere_in_world != nullptr) {
        // |o + s d − c|² = r²: a s² + 2 b s + c = 0.
        const Eigen::Vector3d offset = origin - *sphere_in_world;
        const double a = direction.squaredNorm(), b = direction.dot(offset);
        const double c = offset.squaredNorm() - options.sphere_radius_m * options.sphere_radius_m;
        const double discriminant = b * b - a * c;
        if (discriminant >= 0) {
          const double s = (-b - std::sqrt(discriminant)) / a;
          if (s > 0) z_m = std::min(z_m, s);
        }
      }
      if (!std::isfinite(z_m)) continue;
      if (options.noise) {
        double disparity =
            disparity_model.DisparityFromDepth(z_m) + disparity_sigma * unit_normal(*rng);
        disparity = std::round(disparity / options.disparity_step) * options.disparity_step;
        z_m = disparity_model.DepthFromDisparity(disparity);
      }
      if (!(z_m >= options.min_depth_m && z_m <= options.max_depth_m)) continue;
      depth_mm[static_cast<size_t>(v) * intrinsics.width + u] =
          static_cast<uint16_t>(std::lround(z_m * 1e3));
    }
  }
  return depth_mm;
}

Calibration PerturbCalibration(const Calibration& calibration, double rotation_deg,
                               double translation_m, uint64_t seed) {
  Rng rng(seed);
  std::normal_distribution<double> unit_normal(0.0, 1.0);
  auto random_direction = [&] {
    Eigen::Vector3d direction(unit_normal(rng), unit_normal(rng), unit_normal(rng));
    return Eigen::Vector3d(direction.normalized());
  };
  Calibration perturbed = calibration;
  for (auto& kinect : perturbed.kinects) {
    const Rigid3 delta = Rigid3::FromAxisAngle(random_direction(), rotation_deg * kPi / 180.0,
                                               translation_m * random_direction());
    // Rotate about the Kinect's own position, then shift it: the error of a pose measured by hand.
    Rigid3 moved = kinect.world_from_kinect;
    moved.rotation = (delta.rotation * moved.rotation).normalized();
    moved.translation += delta.translation;
    kinect.world_from_kinect = moved;
  }
  perturbed.provenance = "perturbed by " + std::to_string(rotation_deg) + " deg, " +
                         std::to_string(translation_m) + " m";
  return perturbed;
}

}  // namespace cylhon
