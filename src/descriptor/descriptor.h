// The cylindrical histogram of oriented normals (CylHON, paper §2.2, eq. 5–8).
//
//   CylHon describer(options);
//   const PreparedCloud cloud = describer.Prepare(points_in_world, normals_in_world);  // once
//   for (double hypothesis_deg : HypothesisAngles(options))
//     describer.Describe(cloud, hypothesis_deg, row);                                   // cheap
//   describer.DescribeAll(cloud, HypothesisAngles(options), rows);  // the same rows, one pass
//
// A hypothesis h (world azimuth of the front, degrees about +z) sets azimuth zero of the cylinder
// AND the frame the normals are expressed in (normal_in_cylinder = Rz(-h) · normal_in_world), so
// rotating a cloud and its hypothesis together leaves the descriptor unchanged.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "descriptor/cylinder_grid.h"
#include "descriptor/polyhedron.h"

namespace cylhon {

/// \brief Which views of a candidate become descriptor rows.
enum class DescribeViews {
  kCpc,     // complete point clouds only (view = -1)
  kSingle,  // single Kinect views only (view >= 1)
  kAll,     // both
};

/// \brief [descriptor]: Table 1 defaults (H 2 m, R 0.5 m, octahedron, 5 × 8 × 8 blocks), D = 2560.
struct DescriptorOptions {
  double height_m = 2.0;          // cylinder height above the floor
  double radius_m = 0.5;          // cylinder radius around the centroid's vertical
  int radial_cuts = 5;            // rings (Fig. 4a)
  int azimuth_cuts = 8;           // sectors (Fig. 4b)
  int axial_cuts = 8;             // sections (Fig. 4c)
  bool equal_area_rings = false;  // ring boundaries at R·sqrt(k/n) instead of equal width
  PolyhedronKind polyhedron = PolyhedronKind::kOctahedron;  // orientation bins (eq. 5)
  bool klaser_threshold = false;  // Kläser's neighbour-threshold variant of eq. 5
  int hypotheses = 4;             // orientation hypotheses: world azimuths 0, 360/N, ... degrees
  bool true_front_rows = true;    // add one row per human at its true frontal direction
  DescribeViews views = DescribeViews::kCpc;  // which candidate views to describe
  int min_points = 1;  // fewer valid points inside the cylinder: skip (counted in the log)

  CylinderGrid grid() const;
  int faces() const;      // bins per block
  int dimension() const;  // D = blocks × faces
  /// \brief Cross-field validation: "" when fine, else what is wrong naming the key(s).
  std::string Check() const;
};

/// \brief The INI binding of [descriptor].
const OptionsBinding<DescriptorOptions>& DescriptorOptionsBinding();

/// \brief The N evenly spaced hypothesis azimuths in degrees, from 0.
std::vector<double> HypothesisAngles(const DescriptorOptions& options);

/// \brief One candidate's per-point cylinder coordinates, computed once for every hypothesis.
struct PreparedCloud {
  std::vector<int32_t> block_base;   // radial + axial part of the block index (azimuth added later)
  std::vector<double> world_sector;  // world azimuth in sector units, [0, azimuth_cuts)
  std::vector<float> normals_xyz;    // world normals, 3 per point
  int points_inside = 0;             // valid points inside the cylinder (described)
  int points_outside = 0;            // valid points outside the cylinder (ignored)
  int points_invalid = 0;            // non-finite point or normal (ignored)
  Eigen::Vector2d axis_xy = Eigen::Vector2d::Zero();  // centroid (x, y) of the valid points, metres
};

/// \brief The fast descriptor: cylinder coordinates once per cloud, azimuth + normal frame per
/// hypothesis.
class CylHon {
 public:
  /// \brief CYLHON_CHECKs that options.Check() is empty (validate user options before).
  explicit CylHon(const DescriptorOptions& options);

  /// \brief Cylinder coordinates of every point (points and normals: same length, world frame).
  /// Points or normals that are not finite are ignored and counted; so are points outside.
  PreparedCloud Prepare(const std::vector<Eigen::Vector3f>& points_in_world,
                        const std::vector<Eigen::Vector3f>& normals_in_world) const;
  /// \brief The same into `cloud`, reusing its memory (for loops over many candidates).
  void Prepare(const std::vector<Eigen::Vector3f>& points_in_world,
               const std::vector<Eigen::Vector3f>& normals_in_world, PreparedCloud* cloud) const;
  /// \brief The same with the cylinder's axis at `axis_xy` (world x, y in metres) instead of the
  /// points' centroid: the dense scan puts the cylinder at each floor-grid cell (detect/scan.h).
  void PrepareAt(const std::vector<Eigen::Vector3f>& points_in_world,
                 const std::vector<Eigen::Vector3f>& normals_in_world,
                 const Eigen::Vector2d& axis_xy, PreparedCloud* cloud) const;

  /// \brief eq. 5–8 for the hypothesis `hypothesis_deg`; writes dimension() floats to `descriptor`.
  void Describe(const PreparedCloud& cloud, double hypothesis_deg, float* descriptor) const;
  std::vector<float> Describe(const PreparedCloud& cloud, double hypothesis_deg) const;
  /// \brief Describe for every hypothesis in one pass over the points: row k (dimension() floats
  /// at descriptors + k · dimension()) is bit for bit Describe(cloud, hypotheses_deg[k]).
  void DescribeAll(const PreparedCloud& cloud, const std::vector<double>& hypotheses_deg,
                   float* descriptors) const;

  int dimension() const { return dimension_; }
  const Polyhedron& polyhedron() const { return polyhedron_; }
  const CylinderGrid& grid() const { return grid_; }

 private:
  // Prepare (axis_xy null: the valid points' centroid, as CylinderAxisXY) and PrepareAt.
  void PrepareImpl(const std::vector<Eigen::Vector3f>& points_in_world,
                   const std::vector<Eigen::Vector3f>& normals_in_world,
                   const Eigen::Vector2d* axis_xy, PreparedCloud* cloud) const;
  // DescribeAll for at most 8 hypotheses: one pass over the points.
  void DescribeChunk(const PreparedCloud& cloud, const double* hypotheses_deg, int hypotheses,
                     float* descriptors) const;

  DescriptorOptions options_;
  CylinderGrid grid_;
  Polyhedron polyhedron_;
  int dimension_ = 0;
  // The histograms' layout in DescribeAll (see its kernel): the faces projected in groups of 4,
  // whether each one's antipode is taken as its negation, and where each face's bin lies in a
  // block.
  std::vector<int> group_faces_;
  int groups_ = 0;
  bool paired_ = false;
  int bins_per_block_ = 0;
  std::vector<int> bin_of_face_;
};

/// \brief atan2 to < 1e-9 rad without libm's cost (Prepare's per-point azimuth); (0, 0) gives 0.
double FastAtan2(double y, double x);

/// \brief Centroid (x, y) of the finite points (the cylinder's axis); (0, 0) when there are none.
Eigen::Vector2d CylinderAxisXY(const std::vector<Eigen::Vector3f>& points_in_world,
                               const std::vector<Eigen::Vector3f>& normals_in_world);

}  // namespace cylhon
