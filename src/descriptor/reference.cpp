#include "descriptor/reference.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"

namespace cylhon {

std::vector<float> ReferenceDescriptor(const DescriptorOptions& options,
                                       const std::vector<Eigen::Vector3f>& points_in_world,
                                       const std::vector<Eigen::Vector3f>& normals_in_world,
                                       double hypothesis_deg) {
  CYLHON_CHECK(options.Check().empty());
  CYLHON_CHECK(points_in_world.size() == normals_in_world.size());
  const CylinderGrid grid = options.grid();
  const Polyhedron polyhedron = MakePolyhedron(options.polyhedron);
  const int faces = polyhedron.faces();

  // The cylinder frame: origin on the floor below the centroid, z up, x towards the hypothesis.
  const Eigen::Vector2d axis_xy = CylinderAxisXY(points_in_world, normals_in_world);
  const Eigen::Matrix3d world_from_cylinder_rotation =
      Eigen::AngleAxisd(hypothesis_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d cylinder_from_world_rotation = world_from_cylinder_rotation.transpose();
  const Eigen::Vector3d cylinder_origin_in_world(axis_xy.x(), axis_xy.y(), 0.0);

  std::vector<double> h(size_t(grid.blocks()) * faces, 0.0);
  std::vector<float> projection(faces);
  for (size_t i = 0; i < points_in_world.size(); ++i) {
    if (!points_in_world[i].allFinite() || !normals_in_world[i].allFinite()) continue;
    const Eigen::Vector3d point_in_cylinder =
        cylinder_from_world_rotation *
        (points_in_world[i].cast<double>() - cylinder_origin_in_world);
    const Eigen::Vector3d normal_in_cylinder =
        cylinder_from_world_rotation * normals_in_world[i].cast<double>();
    const int radial = grid.RadialIndex(point_in_cylinder.head<2>().squaredNorm());
    const int axial = grid.AxialIndex(point_in_cylinder.z());
    if (radial < 0 || axial < 0) continue;  // outside the cylinder: ignored
    const int azimuth = grid.AzimuthIndex(std::atan2(point_in_cylinder.y(), point_in_cylinder.x()));
    const int block = grid.BlockIndex(radial, azimuth, axial);
    // eq. 5 (or Kläser's variant), then eq. 7: sum over the block's normals.
    QuantiseNormal(polyhedron, options.klaser_threshold, normal_in_cylinder.cast<float>(),
                   projection.data());
    for (int f = 0; f < faces; ++f) h[size_t(block) * faces + f] += projection[f];
  }

  // eq. 6 per block (empty block: zeros), eq. 8 concatenation in block order.
  std::vector<float> descriptor(h.size(), 0.0f);
  for (int block = 0; block < grid.blocks(); ++block) {
    double sum = 0;
    for (int f = 0; f < faces; ++f) sum += h[size_t(block) * faces + f];
    if (sum <= 0) continue;
    for (int f = 0; f < faces; ++f) {
      descriptor[size_t(block) * faces + f] =
          static_cast<float>(h[size_t(block) * faces + f] / sum);
    }
  }
  return descriptor;
}

}  // namespace cylhon
