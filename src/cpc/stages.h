// The reconstruction's stages one by one (used by reconstruct.cpp, the tests and the benchmark).
// PCL stays inside normals.cpp and segmentation.cpp.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/rigid3.h"
#include "cpc/organized_view.h"
#include "cpc/reconstruct.h"

namespace cylhon {

/// \brief Per-view normals (NormalMethod) on an organized view in its camera frame, oriented towards
/// the sensor at the origin (n · (0 − p) > 0). Points without a reading are skipped. With
/// edge_normals, a point whose integral-image normal is undefined (depth edges, parts a few pixels
/// wide) gets a plane fit on its organized neighbours instead (counted in `edge_fallbacks`); points
/// whose normal is still NaN or degenerate are dropped and counted in `degenerate` (when given).
OrientedCloud EstimateViewNormals(const OrganizedView& view, int kinect,
                                  const ReconstructOptions& options, size_t* degenerate = nullptr,
                                  size_t* edge_fallbacks = nullptr);

/// \brief EstimateViewNormals in two steps, so that the per-pixel second one can be shared among
/// threads (KinectClouds): the integral-image normal of every pixel (NaN where undefined or
/// without a reading; integral methods only), then, for the rows [first_row, end_row), the edge
/// fallback, the orientation and the drops. The rows' clouds joined in row order are
/// EstimateViewNormals's cloud, and their counts add up to its counts.
std::vector<Eigen::Vector3f> IntegralImageNormals(const OrganizedView& view,
                                                  const ReconstructOptions& options);
OrientedCloud FinishViewNormals(const OrganizedView& view,
                                const std::vector<Eigen::Vector3f>& integral_normals, int kinect,
                                const ReconstructOptions& options, int first_row, int end_row,
                                size_t* degenerate = nullptr, size_t* edge_fallbacks = nullptr);

/// \brief The view with each one-pixel dropout filled: a pixel without a reading whose left and
/// right neighbours (else whose upper and lower ones) both have one on the same surface (depth
/// within max_depth_change · z, PCL's edge rule) gets their mean. Kinect v1 loses isolated pixels
/// where another Kinect's pattern falls (the interference dropouts); a window holding one has no
/// integral-image normal, so most points of a three-Kinect frame took the edge fallback. Only the
/// window sums see the filled pixels (NormalMethod::kIntegralAverageGradientFilled): they are not
/// points.
OrganizedView FillDropouts(const OrganizedView& view, double max_depth_change);

/// \brief One Kinect's part of a frame: its view strided by pixel_stride, EstimateViewNormals,
/// eq. 4 into the world, VoxelDownsample; with the counts and each step's thread time.
struct KinectCloud {
  OrientedCloud cloud;
  size_t valid = 0, degenerate = 0, edge = 0;  // readings; dropped normals; edge fallbacks
  double normals_ms = 0, fusion_ms = 0;
};
/// \brief KinectCloud of every view (views[k]: calibration.kinects[k]'s), on `threads` threads: each
/// view's integral-image normals, then its rows in bands (FinishViewNormals), then its fusion, as
/// tasks that start as soon as what they need is done. The same clouds for any thread count.
std::vector<KinectCloud> KinectClouds(const std::vector<OrganizedView>& views,
                                      const Calibration& calibration,
                                      const ReconstructOptions& options, int threads);

/// \brief eq. 4: x_in_world = world_from_kinect * x_in_kinect (normals rotated only).
void TransformCloud(const Rigid3& b_from_a, OrientedCloud* cloud);

/// \brief One point per occupied voxel of edge `voxel_size_m` (mean point, renormalised mean normal),
/// computed per Kinect so every output point keeps the Kinect that saw it. 0 returns the input.
/// When `voxel_of_point` is given it receives, per input point, its output index (-1 when the voxel
/// was dropped because its normals cancelled out).
OrientedCloud VoxelDownsample(const OrientedCloud& cloud, double voxel_size_m,
                              std::vector<int>* voxel_of_point = nullptr);

/// \brief Which family of planes a RANSAC search accepts.
enum class PlaneFamily { kAny, kHorizontal, kVertical };

/// \brief A plane n·x + d = 0 (|n| = 1) and the indices of its inliers.
struct PlaneFit {
  Eigen::Vector4d coefficients = Eigen::Vector4d::Zero();
  std::vector<int> inliers;
};

/// \brief RANSAC (pcl::SACSegmentation) for the best plane of `family` (horizontal: normal within
/// axis_tolerance_deg of `up`; vertical: normal within it of ⊥ `up`), searched on at most
/// options.ransac_max_samples spread points, with inliers counted on all points.
std::optional<PlaneFit> FitPlane(const std::vector<Eigen::Vector3f>& points, PlaneFamily family,
                                 const Eigen::Vector3d& up, double axis_tolerance_deg,
                                 double distance_m, const ReconstructOptions& options);

/// \brief Removes planes (floor, walls) while the best one holds at least plane_min_points points.
/// With floor_and_walls only structure goes: a horizontal plane within floor_max_height_m of z = 0,
/// a vertical one spanning wall_min_width_m; other planes (furniture) stay and are searched past.
/// At most max_planes planes are removed and max_planes kept. With floor_and_walls the horizontal
/// and the vertical search of each round run side by side when `threads` > 1 (same result).
OrientedCloud RemovePlanes(const OrientedCloud& cloud, const ReconstructOptions& options,
                           int* planes_removed = nullptr, int threads = 1);

/// \brief Euclidean clusters (pcl::EuclideanClusterExtraction) of `points`, as index lists, largest
/// first; with merge_stacked_clusters the stacked fragments are merged (MergeStackedClusters) before
/// the cluster_min_points / cluster_max_points bounds apply. The same clusters for any `threads`.
std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                const ReconstructOptions& options, int threads = 1);

/// \brief The ground-plane footprint (centroid, radius about it) and the z range of a cluster.
struct Footprint {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double radius_m = 0;
  double z_min = std::numeric_limits<double>::max();
  double z_max = -std::numeric_limits<double>::max();
};
/// \brief The footprint of points[indices] (indices not empty).
Footprint FootprintOf(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices);

/// \brief Merges clusters that sit one above the other: a fragment whose ground-plane footprint
/// circle lies inside another cluster's (+ merge_margin_m) and whose z range overlaps it by at most
/// merge_max_z_overlap of the lower height joins it. Thin or occluded parts come apart in
/// Euclidean clustering — a table's legs under its top, a lamp's shade above its pole, a fridge's
/// doors — and each piece alone is too small or too planar to pass the filters; people beside one
/// another or beside furniture overlap in height and stay apart. (Munaro et al. 2012, the Table 2
/// baseline, merges clusters close in floor coordinates for the same reason.) Largest first.
std::vector<std::vector<int>> MergeStackedClusters(const std::vector<Eigen::Vector3f>& points,
                                                   std::vector<std::vector<int>> clusters,
                                                   const ReconstructOptions& options);

/// \brief How much a cluster is one plane (paper §2.1: "if the sub-cloud is composed mainly of planar
/// surfaces then it is removed" — the remnants of floor and walls).
struct Planarity {
  double ratio = 0;        // fraction of the points within cluster_plane_distance_m of the best plane
  double thickness_m = 0;  // extent of the points along that plane's normal (0.5 %..99.5 %)
  /// \brief A remnant: ratio above max_planar_ratio and thin (thickness at most
  /// planar_max_thickness_m). A seat on legs, a table top over its pedestal or a box showing a side
  /// hold one dominant plane too but are thick, and stay candidates.
  bool IsPlanar(const ReconstructOptions& options) const;
};
/// \brief The best RANSAC plane of `points` and how much of the cluster it explains.
Planarity PlanarityOf(const std::vector<Eigen::Vector3f>& points, const ReconstructOptions& options);

}  // namespace cylhon

namespace cylhon {
/// \brief An organized PCD frame (camera frame, metres; io/pcd.h) as a view; throws cylhon::Error
/// naming the file when it is missing, truncated, corrupt or not organized.
OrganizedView ReadPcdView(const std::string& path);
}  // namespace cylhon
