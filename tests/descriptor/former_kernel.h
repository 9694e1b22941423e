// The fast descriptor as it was before the one-pass SIMD kernel (commit 7eec066: Prepare's
// per-point cylinder coordinates, then one scalar pass over the points per hypothesis), frozen
// here so the tests can demand that CylHon still gives these exact bits: the shipped models and the
// committed results were computed with it. It differs from ReferenceDescriptor at rounding level
// (float bins, atan2 once in the world frame), which the property tests bound separately. Do not
// optimise this file.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "descriptor/descriptor.h"

namespace cylhon::testing {

inline double FormerAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double num = swap ? ax : ay, den = swap ? ay : ax;
  if (den == 0) return 0.0;
  const bool big = num > 0.41421356237309503 * den;
  const double u = big ? (num - den) / (num + den) : num / den;
  const double v = -u * u;
  const double v2 = v * v, v4 = v2 * v2, v8 = v4 * v4;
  const double p01 = 1.0 + v * (1.0 / 3), p23 = 1.0 / 5 + v * (1.0 / 7);
  const double p45 = 1.0 / 9 + v * (1.0 / 11), p67 = 1.0 / 13 + v * (1.0 / 15);
  const double p89 = 1.0 / 17 + v * (1.0 / 19);
  const double series = (p01 + v2 * p23) + v4 * (p45 + v2 * p67) + v8 * p89;
  double angle = u * series + (big ? M_PI / 4 : 0.0);
  angle = swap ? M_PI / 2 - angle : angle;
  angle = x < 0 ? M_PI - angle : angle;
  return y < 0 ? -angle : angle;
}

/// \brief The former CylHon::Prepare (or PrepareAt `axis`) + Describe of one cloud for
/// `hypothesis_deg`.
inline std::vector<float> FormerDescriptor(const DescriptorOptions& options,
                                           const std::vector<Eigen::Vector3f>& points_in_world,
                                           const std::vector<Eigen::Vector3f>& normals_in_world,
                                           double hypothesis_deg,
                                           const Eigen::Vector2d* axis = nullptr) {
  const CylinderGrid grid = options.grid();
  const Polyhedron polyhedron = MakePolyhedron(options.polyhedron);
  const Eigen::Vector2d axis_xy =
      axis != nullptr ? *axis : CylinderAxisXY(points_in_world, normals_in_world);
  // Prepare.
  std::vector<int32_t> block_base;
  std::vector<double> world_sector;
  std::vector<float> normals;
  const double sectors = grid.azimuth_cuts;
  const double sectors_per_rad = 1.0 / grid.sector_rad();
  const double outer_squared = grid.radius_m * grid.radius_m;
  const double rings_per_m = grid.radial_cuts / grid.radius_m;
  const double rings_per_m2 = grid.radial_cuts / outer_squared;
  const double sections_per_m = grid.axial_cuts / grid.height_m;
  for (size_t i = 0; i < points_in_world.size(); ++i) {
    const Eigen::Vector3f& point = points_in_world[i];
    const Eigen::Vector3f& normal = normals_in_world[i];
    if (!point.allFinite() || !normal.allFinite()) continue;
    const double dx = double(point.x()) - axis_xy.x();
    const double dy = double(point.y()) - axis_xy.y();
    const double radius_squared = dx * dx + dy * dy;
    const double z = point.z();
    if (!(radius_squared <= outer_squared) || !(z >= 0.0 && z <= grid.height_m)) continue;
    const double ring = grid.equal_area_rings ? radius_squared * rings_per_m2
                                              : std::sqrt(radius_squared) * rings_per_m;
    const int radial = std::min(static_cast<int>(ring), grid.radial_cuts - 1);
    const int axial = std::min(static_cast<int>(z * sections_per_m), grid.axial_cuts - 1);
    double sector = FormerAtan2(dy, dx) * sectors_per_rad;
    if (sector < 0) sector += sectors;
    if (sector >= sectors) sector -= sectors;
    block_base.push_back(grid.BlockIndex(radial, 0, axial));
    world_sector.push_back(sector);
    normals.insert(normals.end(), {normal.x(), normal.y(), normal.z()});
  }
  // Describe.
  const int faces = polyhedron.faces();
  const double hypothesis_rad = hypothesis_deg * M_PI / 180.0;
  const double cos_h = std::cos(hypothesis_rad);
  const double sin_h = std::sin(hypothesis_rad);
  std::vector<float> face_x(faces), face_y(faces), face_z(faces);
  for (int f = 0; f < faces; ++f) {
    const Eigen::Vector3f& in_cylinder = polyhedron.face_normals[f];
    face_x[f] = static_cast<float>(cos_h * in_cylinder.x() - sin_h * in_cylinder.y());
    face_y[f] = static_cast<float>(sin_h * in_cylinder.x() + cos_h * in_cylinder.y());
    face_z[f] = in_cylinder.z();
  }
  double shift = hypothesis_rad / grid.sector_rad();
  shift -= sectors * std::floor(shift / sectors);
  if (shift >= sectors) shift = 0;
  const bool klaser = options.klaser_threshold && polyhedron.neighbour_cos > 0;
  std::vector<float> histogram(size_t(grid.blocks()) * faces, 0.0f);
  std::vector<float> projection(faces);
  for (size_t i = 0; i < block_base.size(); ++i) {
    double sector_pos = world_sector[i] - shift;
    if (sector_pos < 0) sector_pos += sectors;
    const int sector = std::min(static_cast<int>(sector_pos), grid.azimuth_cuts - 1);
    float* bins = histogram.data() + size_t(block_base[i] + sector * grid.radial_cuts) * faces;
    const float nx = normals[3 * i], ny = normals[3 * i + 1], nz = normals[3 * i + 2];
    for (int f = 0; f < faces; ++f) {
      projection[f] = std::max(0.0f, nx * face_x[f] + ny * face_y[f] + nz * face_z[f]);
    }
    if (klaser) {
      const float length = std::sqrt(nx * nx + ny * ny + nz * nz);
      const float threshold = polyhedron.neighbour_cos * length;
      float squared = 0;
      for (int f = 0; f < faces; ++f) {
        projection[f] = std::max(0.0f, projection[f] - threshold);
        squared += projection[f] * projection[f];
      }
      if (squared > 0) {
        const float scale = length / std::sqrt(squared);
        for (int f = 0; f < faces; ++f) projection[f] *= scale;
      }
    }
    for (int f = 0; f < faces; ++f) bins[f] += projection[f];
  }
  std::vector<float> descriptor(histogram.size());
  for (int block = 0; block < grid.blocks(); ++block) {
    const float* bins = histogram.data() + size_t(block) * faces;
    double sum = 0;
    for (int f = 0; f < faces; ++f) sum += bins[f];
    for (int f = 0; f < faces; ++f) {
      descriptor[size_t(block) * faces + f] = sum > 0 ? static_cast<float>(bins[f] / sum) : 0.0f;
    }
  }
  return descriptor;
}

}  // namespace cylhon::testing
