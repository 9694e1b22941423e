// The reconstruction's stages one by one (used by reconstruct.cpp, the tests and the benchmark).
// PCL stays inside normals.cpp and segmentation.cpp.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/rigid3.h"
#include "cpc/organized_view.h"
#include "cpc/reconstruct.h"

namespace cylhon {

/// \brief Per-view normals (NormalMethod) on an organized view in its camera frame, oriented towards
/// the sensor at the origin (n · (0 − p) > 0). Points without a reading are skipped; points whose
/// normal is NaN or degenerate are dropped and counted in `degenerate` (when given).
OrientedCloud EstimateViewNormals(const OrganizedView& view, int kinect,
                                  const ReconstructOptions& options, size_t* degenerate = nullptr);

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
OrientedCloud RemovePlanes(const OrientedCloud& cloud, const ReconstructOptions& options,
                           int* planes_removed = nullptr);

/// \brief Euclidean clusters (pcl::EuclideanClusterExtraction) of `points`, as index lists.
std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                const ReconstructOptions& options);

/// \brief The fraction of `points` within cluster_plane_distance_m of their best RANSAC plane.
double PlanarRatio(const std::vector<Eigen::Vector3f>& points, const ReconstructOptions& options);

}  // namespace cylhon

namespace cylhon {
/// \brief An organized PCD frame (camera frame, metres; io/pcd.h) as a view; throws cylhon::Error
/// naming the file when it is missing, truncated, corrupt or not organized.
OrganizedView ReadPcdView(const std::string& path);
}  // namespace cylhon
