// Random clouds for the descriptor tests: points around a vertical axis, some outside the cylinder,
// random unit normals. Seeded, so every test run sees the same clouds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/rng.h"

namespace cylhon::testing {

struct Cloud {
  std::vector<Eigen::Vector3f> points_in_world;
  std::vector<Eigen::Vector3f> normals_in_world;
};

/// \brief `count` points uniform in a cylinder of radius 0.6 m around (centre_x, centre_y), z in
/// [-0.1, 2.1] m (so some fall outside the default 0.5 m × 2 m cylinder), with random unit normals.
inline Cloud RandomCloud(uint64_t seed, int count, double centre_x = 0.3, double centre_y = -0.7) {
  Rng rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Cloud cloud;
  for (int i = 0; i < count; ++i) {
    const double radius = 0.6 * std::sqrt(unit(rng));
    const double azimuth = 2.0 * M_PI * unit(rng);
    cloud.points_in_world.emplace_back(static_cast<float>(centre_x + radius * std::cos(azimuth)),
                                       static_cast<float>(centre_y + radius * std::sin(azimuth)),
                                       static_cast<float>(-0.1 + 2.2 * unit(rng)));
    Eigen::Vector3d normal(gauss(rng), gauss(rng), gauss(rng));
    cloud.normals_in_world.push_back(normal.normalized().cast<float>());
  }
  return cloud;
}

/// \brief The cloud rotated by `angle_deg` about the vertical through (axis_x, axis_y), normals
/// too.
inline Cloud RotatedAboutVertical(const Cloud& cloud, double angle_deg, double axis_x,
                                  double axis_y) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(angle_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d axis(axis_x, axis_y, 0.0);
  Cloud out;
  for (size_t i = 0; i < cloud.points_in_world.size(); ++i) {
    out.points_in_world.push_back(
        (rotation * (cloud.points_in_world[i].cast<double>() - axis) + axis).cast<float>());
    out.normals_in_world.push_back(
        (rotation * cloud.normals_in_world[i].cast<double>()).cast<float>());
  }
  return out;
}

}  // namespace cylhon::testing
