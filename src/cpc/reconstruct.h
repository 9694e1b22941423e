// Reconstruction (paper §2.1, DESIGN §4.3 → §4.4): per-view back-projection (eq. 3) and normals,
// fusion into the complete point cloud (CPC, eq. 4), plane removal (RANSAC), Euclidean clustering and
// rejection of planar or out-of-size clusters, then one candidate per cluster — its CPC cloud and the
// part each Kinect saw — matched to the recording's labels by footprint.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/run_options.h"
#include "cpc/organized_view.h"
#include "io/calibration_file.h"
#include "io/recording.h"
#include "io/stores.h"

namespace cylhon {

/// \brief How per-view normals are estimated (paper §2.2: least-squares plane fit, Holz 2012).
enum class NormalMethod {
  kIntegralAverageGradient,  // integral images on the organized view, AVERAGE_3D_GRADIENT (fast)
  kIntegralAverageGradientFilled,  // the same on the view with its one-pixel dropouts filled
                                   // (FillDropouts, stages.h): fewer edge fallbacks (realtime.ini)
  kIntegralCovariance,       // integral images, COVARIANCE_MATRIX (plane fit over the window)
  kKnnPlaneFit,              // k nearest neighbours, least-squares plane (pcl::NormalEstimation)
};

/// \brief Which planes the RANSAC loop looks for.
enum class PlaneModel {
  kAny,            // any orientation (SACMODEL_PLANE)
  kFloorAndWalls,  // horizontal (normal ∥ z) or vertical (normal ⊥ z) planes only
};

/// \brief [reconstruct]: every threshold of the reconstruction.
struct ReconstructOptions {
  int pixel_stride = 2;                // use every n-th pixel in u and v (1 = full resolution)
  double min_depth_m = 0.4;            // depth readings nearer are dropped (Kinect v1 minimum)
  double max_depth_m = 6.0;            // depth readings farther are dropped (noise grows as z²)
  NormalMethod normal_method = NormalMethod::kIntegralAverageGradient;  // per-view normals
  double normal_smoothing_px = 6.0;    // integral images: window size (px of the strided image)
  double max_depth_change = 0.02;      // integral images: depth-change factor marking an edge
  int normal_k = 16;                   // kNN plane fit: neighbours per point
  bool edge_normals = true;            // integral images: fit the undefined ones on organized neighbours
  double voxel_size_m = 0.02;          // per-view voxel downsampling in the world (0 = none)
  bool estimate_floor = false;         // find the floor (largest near-horizontal plane), set z = 0 there
  double floor_max_tilt_deg = 30.0;    // floor estimate: normal within this angle of the up guess
  PlaneModel plane_model = PlaneModel::kFloorAndWalls;  // planes removed by RANSAC
  double plane_distance_m = 0.03;      // RANSAC inlier distance to a plane
  int plane_min_points = 3000;         // remove planes while one holds at least this many points
  int max_planes = 8;                  // at most this many planes removed per frame
  double plane_axis_tolerance_deg = 10.0;  // floor/walls: allowed tilt from horizontal/vertical
  double floor_max_height_m = 0.15;    // floor/walls: a horizontal plane higher is kept (a table top)
  double wall_min_width_m = 1.5;       // floor/walls: a narrower vertical plane is kept (a fridge door)
  int ransac_iterations = 200;         // RANSAC iterations per plane search
  int ransac_max_samples = 5000;       // a plane is searched on at most this many (spread) points
  double cluster_tolerance_m = 0.05;   // Euclidean clustering: neighbour distance
  int cluster_min_points = 150;        // clusters with fewer points are dropped
  int cluster_max_points = 1000000;    // clusters with more points are dropped
  bool merge_stacked_clusters = true;  // merge fragments that sit above one another (stages.h)
  double merge_margin_m = 0.05;        // stacked: one footprint circle inside the other's + this
  double merge_max_z_overlap = 0.2;    // stacked: z ranges overlap by at most this × the lower height
  double cluster_plane_distance_m = 0.02;  // planarity test: inlier distance
  double max_planar_ratio = 0.8;       // clusters with more plane inliers than this ratio ...
  double planar_max_thickness_m = 0.15;  // ... and at most this thick along its normal are dropped
  double min_height_m = 0.3;           // clusters lower (top above the floor) are dropped
  double max_height_m = 2.5;           // clusters taller (z extent) are dropped
  double min_footprint_m = 0.1;        // clusters with a smaller horizontal diameter are dropped
  double max_footprint_m = 3.5;        // clusters with a larger horizontal diameter are dropped (a bed
                                       // or a sofa measures 2.5-3.3 m corner to corner)
  int min_view_points = 30;            // a Kinect's part of a candidate is stored when this large
  double label_margin_m = 0.15;        // label matching: centroid within radius_m + margin
};
const OptionsBinding<ReconstructOptions>& ReconstructOptionsBinding();

/// \brief What happened to one frame: counts and the wall time of each stage (milliseconds; with
/// several threads a stage's time is its span, not the sum over threads).
struct FrameReport {
  double back_projection_ms = 0;
  double normals_ms = 0;
  double fusion_ms = 0;
  double plane_removal_ms = 0;
  double clustering_ms = 0;
  size_t valid_points = 0;        // back-projected points used (after the pixel stride)
  size_t edge_normals = 0;        // integral-image normals undefined, fitted on organized neighbours
  size_t degenerate_normals = 0;  // points dropped because their normal was NaN / degenerate
  size_t fused_points = 0;        // CPC points after voxel downsampling
  int planes_removed = 0;
  size_t points_after_planes = 0;
  int clusters_found = 0;
  int clusters_rejected = 0;      // planar or out of size bounds
  double TotalMs() const;
  /// \brief Adds another frame's times and counts (totals over frames).
  void Add(const FrameReport& other);
};

/// \brief One cluster: its CPC cloud (view = -1) and the part each Kinect saw (view = i, 1-based).
struct FrameCandidate {
  Candidate cpc;
  std::vector<Candidate> views;
};

/// \brief The whole pipeline on one frame, no disk access: views[i] is Kinect i+1's organized cloud
/// in its camera frame. Candidates come out unlabelled (label -1, empty sample_id). When
/// `remaining` is given it receives the fused cloud after floor/wall removal, before clustering
/// (world frame; what the dense scan of detect/scan.h works on). `threads`: the per-Kinect stages,
/// the plane searches and the cluster tests run on that many threads (the result does not depend
/// on it).
std::vector<FrameCandidate> ReconstructFrame(const std::vector<OrganizedView>& views,
                                             const Calibration& calibration,
                                             const ReconstructOptions& options,
                                             FrameReport* report = nullptr,
                                             OrientedCloud* remaining = nullptr, int threads = 1);

/// \brief The same from depth images (back-projected with each Kinect's intrinsics, eq. 3).
std::vector<FrameCandidate> ReconstructDepthFrame(const std::vector<DepthImage>& depths,
                                                  const Calibration& calibration,
                                                  const ReconstructOptions& options,
                                                  FrameReport* report = nullptr);

/// \brief Matches candidates to the frame's labels by footprint: a cluster whose CPC centroid (x, y)
/// lies within radius_m + label_margin_m of a label's (x_m, y_m) may take it; each label goes to one
/// candidate, the largest. Matched: label 1 human / 0 object, subject, frontal_deg; others -1
/// (background remnant). Sets sample_id on every candidate and view.
void MatchLabels(std::vector<FrameCandidate>* candidates, const std::vector<FrameLabel>& labels,
                 const std::string& sample_id, const ReconstructOptions& options);

/// \brief The floor-aligned world: estimates the floor (largest plane within floor_max_tilt_deg of
/// `up_guess`) in `points_in_world` and returns aligned_from_world (floor z = 0, z up along the
/// floor's normal, `viewer_in_world` above it). Throws cylhon::Error when no such plane is found.
Rigid3 EstimateFloorAlignment(const std::vector<Eigen::Vector3f>& points_in_world,
                              const Eigen::Vector3d& up_guess, const Eigen::Vector3d& viewer_in_world,
                              const ReconstructOptions& options);

/// \brief Reconstructs every frame of every session of a recording that `shard` owns (frames numbered
/// across sessions in order), from ONI when recording.ini has has_oni, else from PCD. Throws
/// cylhon::Error naming the file for a missing Kinect, a truncated/corrupt ONI or PCD, or a
/// calibration (named `calibration_name`) whose Kinect count differs from the recording's.
CandidateSet Reconstruct(const std::string& recording_dir, const Calibration& calibration,
                         const ReconstructOptions& options, const Shard& shard = Shard(),
                         const std::string& calibration_name = "calibration");

/// \brief One frame of a recording as organized views (views[k] is Kinect k+1's, camera frame,
/// readings outside [min_depth_m, max_depth_m] NaN); `back_projection_ms` is the CPU time spent
/// back-projecting ONI depth (0 for PCD).
using RecordingFrameSink =
    std::function<void(const std::string& session, int frame, std::vector<OrganizedView>* views,
                       double back_projection_ms)>;

/// \brief Reads every frame of every session that `shard` owns (frames numbered across sessions in
/// order), from ONI when recording.ini has has_oni, else from PCD (frames counted from
/// kinect1_<frame>.pcd), and hands each to `sink`. labels.csv is not read. Throws cylhon::Error as
/// Reconstruct does.
void ForEachRecordingFrame(const std::string& recording_dir, const Calibration& calibration,
                           const ReconstructOptions& options, const Shard& shard,
                           const std::string& calibration_name, const RecordingFrameSink& sink);

}  // namespace cylhon
