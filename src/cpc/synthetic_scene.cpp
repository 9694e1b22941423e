#include "cpc/synthetic_scene.h"

#include <cmath>
#include <limits>
#include <random>

#include "core/rng.h"

namespace cylhon {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Ray x(t) = origin + t * direction; every function returns the smallest t > 0 or kNoHit.
double HitPlane(const SyntheticScene::Plane& plane, const Eigen::Vector3d& origin,
                const Eigen::Vector3d& direction) {
  const double denominator = plane.normal.dot(direction);
  if (std::abs(denominator) < 1e-12) return kNoHit;
  const double t = -(plane.normal.dot(origin) + plane.offset) / denominator;
  return t > 1e-9 ? t : kNoHit;
}

double HitCylinder(const SyntheticScene::Cylinder& cylinder, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& direction) {
  double best = kNoHit;
  const Eigen::Vector2d offset = origin.head<2>() - cylinder.center_xy;
  const Eigen::Vector2d d_xy = direction.head<2>();
  const double a = d_xy.squaredNorm();
  const double b = 2 * offset.dot(d_xy);
  const double c = offset.squaredNorm() - cylinder.radius_m * cylinder.radius_m;
  const double discriminant = b * b - 4 * a * c;
  if (a > 1e-12 && discriminant >= 0) {
    for (double sign : {-1.0, 1.0}) {
      const double t = (-b + sign * std::sqrt(discriminant)) / (2 * a);
      const double z = origin.z() + t * direction.z();
      if (t > 1e-9 && z >= 0 && z <= cylinder.height_m) best = std::min(best, t);
    }
  }
  if (std::abs(direction.z()) > 1e-12) {  // the top cap
    const double t = (cylinder.height_m - origin.z()) / direction.z();
    const Eigen::Vector3d hit = origin + t * direction;
    if (t > 1e-9 && (hit.head<2>() - cylinder.center_xy).norm() <= cylinder.radius_m) {
      best = std::min(best, t);
    }
  }
  return best;
}

double HitBox(const SyntheticScene::Box& box, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& direction) {
  double t_near = -kNoHit, t_far = kNoHit;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(direction[axis]) < 1e-12) {
      if (origin[axis] < box.min_corner[axis] || origin[axis] > box.max_corner[axis]) return kNoHit;
      continue;
    }
    double t0 = (box.min_corner[axis] - origin[axis]) / direction[axis];
    double t1 = (box.max_corner[axis] - origin[axis]) / direction[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far || t_far <= 1e-9) return kNoHit;
  return t_near > 1e-9 ? t_near : t_far;
}

}  // namespace

SyntheticScene SyntheticScene::Room(double half_size_m, bool walls) {
  SyntheticScene scene;
  scene.planes.push_back({Eigen::Vector3d::UnitZ(), 0.0});
  if (walls) {
    scene.planes.push_back({-Eigen::Vector3d::UnitX(), half_size_m});
    scene.planes.push_back({Eigen::Vector3d::UnitX(), half_size_m});
    scene.planes.push_back({-Eigen::Vector3d::UnitY(), half_size_m});
    scene.planes.push_back({Eigen::Vector3d::UnitY(), half_size_m});
  }
  return scene;
}

DepthImage RenderDepth(const SyntheticScene& scene, const KinectCalibration& kinect,
                       double max_depth_m, double noise_sigma_m, uint64_t seed) {
  const Intrinsics& intrinsics = kinect.intrinsics;
  DepthImage image;
  image.width = intrinsics.width;
  image.height = intrinsics.height;
  image.depth_mm.assign(static_cast<size_t>(image.width) * image.height, 0);
  const Eigen::Matrix3d world_from_kinect_rotation = kinect.world_from_kinect.RotationMatrix();
  const Eigen::Vector3d origin = kinect.world_from_kinect.translation;
  Rng rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma_m > 0 ? noise_sigma_m : 1.0);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      // Ray through the pixel with unit z in the camera: the hit's t is its depth (eq. 3 inverted).
      const Eigen::Vector3d direction = world_from_kinect_rotation * intrinsics.Ray(u, v);
      double t = kNoHit;
      for (const auto& plane : scene.planes) t = std::min(t, HitPlane(plane, origin, direction));
      for (const auto& cylinder : scene.cylinders) t = std::min(t, HitCylinder(cylinder, origin, direction));
      for (const auto& box : scene.boxes) t = std::min(t, HitBox(box, origin, direction));
      if (noise_sigma_m > 0 && std::isfinite(t)) t += noise(rng);
      if (!(t <= max_depth_m) || t <= 0) continue;
      image.depth_mm[static_cast<size_t>(v) * image.width + u] =
          static_cast<uint16_t>(std::lround(t * 1000.0));
    }
  }
  return image;
}

Calibration RingOfKinects(int count, double radius_m, double height_m, const Eigen::Vector3d& target,
                          const Intrinsics& intrinsics) {
  Calibration calibration;
  calibration.provenance = "synthetic ring of Kinects";
  for (int k = 0; k < count; ++k) {
    const double angle = 2 * 3.14159265358979323846 * k / count;
    const Eigen::Vector3d eye(radius_m * std::cos(angle), radius_m * std::sin(angle), height_m);
    // Camera axes in the world: z forward (to the target), x right, y down.
    const Eigen::Vector3d forward = (target - eye).normalized();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d down = forward.cross(right);
    Eigen::Matrix3d world_from_kinect_rotation;
    world_from_kinect_rotation << right, down, forward;
    KinectCalibration kinect;
    kinect.intrinsics = intrinsics;
    kinect.world_from_kinect = Rigid3(Eigen::Quaterniond(world_from_kinect_rotation), eye);
    calibration.kinects.push_back(kinect);
  }
  return calibration;
}

}  // namespace cylhon
