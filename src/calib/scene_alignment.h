// Stage B input (calibration): where the Kinects see the same surfaces of the scene.
// Each depth frame is cut into square blocks; a block whose readings lie on a plane (within their
// noise) becomes a local plane: a point on it (at the block's mean ray), its normal (towards the
// Kinect) and its uncertainty. Blocks do not overlap, so their residuals are independent. The plane
// is fitted where the Kinect's noise lives: its disparity (∝ 1/z) has constant Gaussian noise, and
// a plane n·p = δ is linear in inverse depth over the image, 1/z = θ·(x, y, 1) with x, y the
// normalised image coordinates and θ = n / δ — so the fit is linear least squares with equal
// weights, unbiased and efficient, where a PCA plane through the noisy points would tilt towards
// the rays (the noise runs along them, not across the plane). The readings' lateral noise (x, y
// themselves noisy) is taken out of the normal equations (errors-in-variables correction). A block
// of Kinect i is matched projectively to Kinect j: its point, taken through the current
// world_from_kinect poses into j's image, falls in one of j's blocks; the match is kept when that
// block is a plane too, faces the same way (normals within max_normal_angle_deg) and lies within
// max_distance_m. The residual is point_to_plane_cost.h's; stage_b.cpp solves and re-matches in an
// outer loop.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/rigid3.h"

namespace cylhon {

/// \brief How the scene's planes are cut out and matched.
struct SceneAlignmentOptions {
  int block_px = 8;                     // square blocks of block_px × block_px pixels
  double min_valid_fraction = 0.6;      // a block needs this share of readings
  double max_plane_rms_sigmas = 1.5;    // plane fit rms / the readings' expected noise, at most
  double depth_noise_coeff = 1.425e-3;  // Kinect depth noise sigma_z = coeff · z² (1/m)
  double lateral_noise_px = 0.4;  // Kinect lateral noise: sigma of a reading's pixel offset (px)
  double min_depth_m = 0.4;       // readings nearer are ignored
  double max_depth_m = 5.0;       // readings farther are ignored
  double max_distance_m = 0.05;   // a match's distance along the normal, at most
  double max_normal_angle_deg = 20.0;  // a match's normals agree within this

  /// \brief "" when valid, else what is wrong (naming the field).
  std::string Check() const;
};

/// \brief One Kinect frame's local planes, block by block (row-major, blocks_wide × blocks_high).
struct ScenePlanes {
  int block_px = 8;
  int blocks_wide = 0;
  int blocks_high = 0;
  std::vector<char> valid;                           // the block is a plane
  std::vector<Eigen::Vector3d> centroids_in_kinect;  // on the plane, at the block's mean ray
  std::vector<Eigen::Vector3d> normals_in_kinect;    // unit, towards the Kinect
  std::vector<double> sigmas_m;                      // the centroid's uncertainty along the normal
  // The plane as inverse depth, θ · p = 1 (1/z linear in the image: θ·(x, y, 1) = 1/z), and θ's
  // covariance: the distance's variance at p is pᵀ Cov(θ) p / ‖θ‖².
  std::vector<Eigen::Vector3d> inverse_depth_planes;
  std::vector<Eigen::Matrix3d> inverse_depth_covariances;
  /// \brief The variance (m²) of the plane's distance at `point_in_kinect` (near block `block`).
  double DistanceVariance(size_t block, const Eigen::Vector3d& point_in_kinect) const;
  int ValidCount() const;
};

/// \brief The local planes of one depth frame (mm, row-major intrinsics.width × height).
ScenePlanes FitScenePlanes(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                           const SceneAlignmentOptions& options);

/// \brief A plane of Kinect i matched to a plane of Kinect j (both in their own frames).
struct SceneMatch {
  int kinect_i = 0;
  int kinect_j = 0;
  Eigen::Vector3d point_in_kinect_i = Eigen::Vector3d::Zero();        // i's centroid
  Eigen::Vector3d plane_point_in_kinect_j = Eigen::Vector3d::Zero();  // j's centroid
  Eigen::Vector3d plane_normal_in_kinect_j = Eigen::Vector3d::Zero();
  double sigma_m = 0;  // of the distance: i's plane at its centroid and j's plane where i's lands
};

/// \brief Every match of one capture (views[k] is Kinect k's planes) for every ordered pair i ≠ j.
std::vector<SceneMatch> MatchScene(const std::vector<ScenePlanes>& views,
                                   const std::vector<Intrinsics>& intrinsics,
                                   const std::vector<Rigid3>& world_from_kinect,
                                   const SceneAlignmentOptions& options);

/// \brief The distance (m) along j's normal of a match under the given poses.
double MatchDistance(const SceneMatch& match, const std::vector<Rigid3>& world_from_kinect);

}  // namespace cylhon
