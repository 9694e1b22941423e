// The reconstruction pipeline (paper §2.1) composed from its stages (stages.h), the label matching
// and the recording reader.
#include "cpc/reconstruct.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <algorithm>
#include <map>
#include <numeric>
#include <optional>

#include "core/error.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/version.h"
#include "cpc/stages.h"
#include "io/oni.h"

namespace cylhon {
namespace {

// Stage times are wall time: a stage run on several threads takes its span (real time is the goal).
using Clock = std::chrono::steady_clock::time_point;
Clock Now() { return std::chrono::steady_clock::now(); }
double MsSince(Clock start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

Candidate MakeCandidate(const OrientedCloud& cloud, int view) {
  Candidate candidate;
  candidate.points_in_world = cloud.points;
  candidate.normals_in_world = cloud.normals;
  candidate.view = view;
  return candidate;
}

// Height (z extent and top) and footprint diameter (twice the largest horizontal distance from the
// centroid) of a cluster in the floor-aligned world.
struct ClusterShape {
  double top_m = 0;
  double height_m = 0;
  double footprint_m = 0;
};

ClusterShape ShapeOf(const std::vector<Eigen::Vector3f>& points) {
  std::vector<int> all(points.size());
  std::iota(all.begin(), all.end(), 0);
  const Footprint footprint = FootprintOf(points, all);
  ClusterShape shape;
  shape.top_m = footprint.z_max;
  shape.height_m = footprint.z_max - footprint.z_min;
  shape.footprint_m = 2 * footprint.radius_m;
  return shape;
}

}  // namespace

const OptionsBinding<ReconstructOptions>& ReconstructOptionsBinding() {
  static const auto* binding = [] {
    using O = ReconstructOptions;
    auto* b = new OptionsBinding<O>(
        "reconstruct", "depth -> per-view normals -> CPC (eq. 4) -> plane removal -> clusters");
    b->Int("pixel_stride", &O::pixel_stride, 1, 16, "use every n-th pixel in u and v (1 = all)")
        .Real("min_depth_m", &O::min_depth_m, 0.0, 20.0, "depth readings nearer are dropped (m)")
        .Real("max_depth_m", &O::max_depth_m, 0.1, 20.0, "depth readings farther are dropped (m)")
        .Choice("normal_method", &O::normal_method,
                {{"integral_average_gradient", NormalMethod::kIntegralAverageGradient},
                 {"integral_average_gradient_filled", NormalMethod::kIntegralAverageGradientFilled},
                 {"integral_covariance", NormalMethod::kIntegralCovariance},
                 {"knn", NormalMethod::kKnnPlaneFit}},
                "per-view normals: integral images (three variants; _filled: on the view with its "
                "one-pixel dropouts filled for the window sums, not as points) or k-nearest-neighbour "
                "plane fit")
        .Real("normal_smoothing_px", &O::normal_smoothing_px, 1.0, 100.0,
              "integral images: window size (pixels of the strided image)")
        .Real("max_depth_change", &O::max_depth_change, 0.001, 1.0,
              "integral images: depth-change factor marking an edge")
        .Int("normal_k", &O::normal_k, 3, 200, "knn: neighbours per point")
        .Flag("edge_normals", &O::edge_normals,
              "integral images: where the normal is undefined (depth edges, parts a few pixels wide), "
              "fit a plane on the organized neighbours instead of dropping the point")
        .Real("voxel_size_m", &O::voxel_size_m, 0.0, 1.0,
              "per-view voxel downsampling in the world (m, 0 = none)")
        .Flag("estimate_floor", &O::estimate_floor,
              "find the floor (largest near-horizontal plane) and put z = 0 there (one real Kinect)")
        .Real("floor_max_tilt_deg", &O::floor_max_tilt_deg, 0.0, 90.0,
              "floor estimate: normal within this angle of the up guess (-y of Kinect 1)")
        .Choice("plane_model", &O::plane_model,
                {{"any", PlaneModel::kAny}, {"floor_and_walls", PlaneModel::kFloorAndWalls}},
                "planes removed: any orientation, or horizontal/vertical only")
        .Real("plane_distance_m", &O::plane_distance_m, 0.001, 1.0, "RANSAC inlier distance (m)")
        .Int("plane_min_points", &O::plane_min_points, 3, 100000000,
             "remove planes while one holds at least this many (downsampled) points")
        .Int("max_planes", &O::max_planes, 0, 100, "at most this many planes removed per frame")
        .Real("plane_axis_tolerance_deg", &O::plane_axis_tolerance_deg, 0.0, 90.0,
              "floor_and_walls: allowed tilt from horizontal/vertical (deg)")
        .Real("floor_max_height_m", &O::floor_max_height_m, 0.0, 10.0,
              "floor_and_walls: a horizontal plane farther from z = 0 is not the floor and stays "
              "(a table top, a seat) (m)")
        .Real("wall_min_width_m", &O::wall_min_width_m, 0.0, 100.0,
              "floor_and_walls: a vertical plane whose inliers span less is not a wall and stays "
              "(a fridge's or wardrobe's front) (m)")
        .Int("ransac_iterations", &O::ransac_iterations, 1, 100000, "RANSAC iterations per search")
        .Int("ransac_max_samples", &O::ransac_max_samples, 100, 100000000,
             "a plane is searched on at most this many spread points")
        .Real("cluster_tolerance_m", &O::cluster_tolerance_m, 0.001, 1.0,
              "Euclidean clustering: neighbour distance (m)")
        .Int("cluster_min_points", &O::cluster_min_points, 1, 100000000,
             "clusters with fewer points are dropped")
        .Int("cluster_max_points", &O::cluster_max_points, 1, 2000000000,
             "clusters with more points are dropped")
        .Flag("merge_stacked_clusters", &O::merge_stacked_clusters,
              "merge clusters that sit above one another (a table's legs and top, a lamp's pole and "
              "shade) before the size bounds")
        .Real("merge_margin_m", &O::merge_margin_m, 0.0, 2.0,
              "stacked: one footprint circle inside the other's, up to this margin (m)")
        .Real("merge_max_z_overlap", &O::merge_max_z_overlap, 0.0, 1.0,
              "stacked: z ranges overlap by at most this fraction of the smaller height")
        .Real("cluster_plane_distance_m", &O::cluster_plane_distance_m, 0.001, 1.0,
              "planarity test: inlier distance (m)")
        .Real("max_planar_ratio", &O::max_planar_ratio, 0.0, 1.0,
              "clusters with a larger fraction of plane inliers, when thin (next key), are dropped")
        .Real("planar_max_thickness_m", &O::planar_max_thickness_m, 0.0, 10.0,
              "thin: the points span at most this along that plane's normal (m; a thick cluster "
              "with one dominant plane, a stool or a table, stays)")
        .Real("min_height_m", &O::min_height_m, 0.0, 10.0,
              "clusters whose top is lower above the floor are dropped (m)")
        .Real("max_height_m", &O::max_height_m, 0.0, 10.0, "clusters taller (z extent) are dropped (m)")
        .Real("min_footprint_m", &O::min_footprint_m, 0.0, 10.0,
              "clusters with a smaller horizontal diameter are dropped (m)")
        .Real("max_footprint_m", &O::max_footprint_m, 0.0, 10.0,
              "clusters with a larger horizontal diameter are dropped (m)")
        .Int("min_view_points", &O::min_view_points, 1, 100000000,
             "a Kinect's part of a candidate is stored when it has at least this many points")
        .Real("label_margin_m", &O::label_margin_m, 0.0, 5.0,
              "label matching: centroid within the footprint radius + this margin (m)")
        .Check([](const O& options) -> std::string {
          if (options.min_depth_m >= options.max_depth_m) return "min_depth_m must be < max_depth_m";
          if (options.min_height_m > options.max_height_m) return "min_height_m must be <= max_height_m";
          if (options.min_footprint_m > options.max_footprint_m) {
            return "min_footprint_m must be <= max_footprint_m";
          }
          if (options.cluster_min_points > options.cluster_max_points) {
            return "cluster_min_points must be <= cluster_max_points";
          }
          return "";
        });
    return b;
  }();
  return *binding;
}

double FrameReport::TotalMs() const {
  return back_projection_ms + normals_ms + fusion_ms + plane_removal_ms + clustering_ms;
}

void FrameReport::Add(const FrameReport& other) {
  back_projection_ms += other.back_projection_ms;
  normals_ms += other.normals_ms;
  fusion_ms += other.fusion_ms;
  plane_removal_ms += other.plane_removal_ms;
  clustering_ms += other.clustering_ms;
  valid_points += other.valid_points;
  edge_normals += other.edge_normals;
  degenerate_normals += other.degenerate_normals;
  fused_points += other.fused_points;
  planes_removed += other.planes_removed;
  points_after_planes += other.points_after_planes;
  clusters_found += other.clusters_found;
  clusters_rejected += other.clusters_rejected;
}

std::vector<FrameCandidate> ReconstructFrame(const std::vector<OrganizedView>& views,
                                             const Calibration& calibration,
                                             const ReconstructOptions& options, FrameReport* report,
                                             OrientedCloud* remaining_out, int threads) {
  if (views.size() != calibration.kinects.size()) {
    throw Error("frame: " + std::to_string(views.size()) + " views but the calibration has " +
                std::to_string(calibration.kinects.size()) + " Kinects");
  }
  FrameReport local_report;
  FrameReport& stats = report ? *report : local_report;

  // Per Kinect: normals in the camera frame (oriented towards that camera), then eq. 4 into the
  // world and the per-Kinect voxel grid. Clouds and counts are joined in Kinect order.
  auto start = Now();
  std::vector<KinectCloud> per_view = KinectClouds(views, calibration, options, threads);
  const double span_ms = MsSince(start);
  start = Now();
  OrientedCloud cpc;
  double normals_ms = 0, fusion_ms = 0;
  for (const KinectCloud& result : per_view) {
    stats.valid_points += result.valid;
    stats.degenerate_normals += result.degenerate;
    stats.edge_normals += result.edge;
    normals_ms += result.normals_ms;
    fusion_ms += result.fusion_ms;
    cpc.Append(result.cloud);
  }
  // The span of the per-Kinect work, shared between the two stages as their thread times are.
  const double normals_share = normals_ms + fusion_ms > 0 ? normals_ms / (normals_ms + fusion_ms) : 1;
  stats.normals_ms += span_ms * normals_share;
  stats.fusion_ms += span_ms * (1 - normals_share) + MsSince(start);
  stats.fused_points = cpc.size();

  start = Now();
  if (options.estimate_floor && cpc.size() >= 3) {
    // One real Kinect: the calibration does not fix the floor. Up is guessed as Kinect 1's −y axis.
    const Rigid3& world_from_kinect = calibration.kinects[0].world_from_kinect;
    const Eigen::Vector3d up_guess = world_from_kinect.RotationMatrix() * Eigen::Vector3d(0, -1, 0);
    const Rigid3 aligned_from_world =
        EstimateFloorAlignment(cpc.points, up_guess, world_from_kinect.translation, options);
    TransformCloud(aligned_from_world, &cpc);
  }
  const OrientedCloud remaining = RemovePlanes(cpc, options, &stats.planes_removed, threads);
  stats.plane_removal_ms += MsSince(start);
  stats.points_after_planes = remaining.size();
  if (remaining_out != nullptr) *remaining_out = remaining;

  start = Now();
  // The clusters' tests (size, planarity) on `threads` threads, kept in cluster order.
  const std::vector<std::vector<int>> clusters =
      EuclideanClusters(remaining.points, options, threads);
  std::vector<std::optional<FrameCandidate>> kept(clusters.size());
  ParallelFor(clusters.size(), threads, [&](size_t c) {
    const OrientedCloud cluster = remaining.Select(clusters[c]);
    const ClusterShape shape = ShapeOf(cluster.points);
    const bool size_ok = shape.top_m >= options.min_height_m && shape.height_m <= options.max_height_m &&
                         shape.footprint_m >= options.min_footprint_m &&
                         shape.footprint_m <= options.max_footprint_m;
    const Planarity planarity = size_ok ? PlanarityOf(cluster.points, options) : Planarity();
    if (!size_ok || planarity.IsPlanar(options)) {
      spdlog::debug("cluster of {} points rejected: top {:.2f} m, height {:.2f} m, footprint {:.2f} m, "
                    "planar ratio {:.2f}, thickness {:.2f} m", cluster.size(), shape.top_m,
                    shape.height_m, shape.footprint_m, planarity.ratio, planarity.thickness_m);
      return;
    }
    FrameCandidate candidate;
    candidate.cpc = MakeCandidate(cluster, -1);
    for (size_t k = 0; k < views.size(); ++k) {
      std::vector<int> seen;
      for (size_t i = 0; i < cluster.size(); ++i) {
        if (cluster.kinect[i] == static_cast<int8_t>(k)) seen.push_back(static_cast<int>(i));
      }
      if (static_cast<int>(seen.size()) < options.min_view_points) continue;
      candidate.views.push_back(MakeCandidate(cluster.Select(seen), static_cast<int>(k) + 1));
    }
    kept[c] = std::move(candidate);
  });
  std::vector<FrameCandidate> candidates;
  for (auto& candidate : kept) {
    ++stats.clusters_found;
    if (!candidate) {
      ++stats.clusters_rejected;
      continue;
    }
    candidates.push_back(std::move(*candidate));
  }
  stats.clustering_ms += MsSince(start);
  return candidates;
}

std::vector<FrameCandidate> ReconstructDepthFrame(const std::vector<DepthImage>& depths,
                                                  const Calibration& calibration,
                                                  const ReconstructOptions& options,
                                                  FrameReport* report) {
  if (depths.size() != calibration.kinects.size()) {
    throw Error("frame: " + std::to_string(depths.size()) + " depth images but the calibration has " +
                std::to_string(calibration.kinects.size()) + " Kinects");
  }
  const auto start = Now();
  std::vector<OrganizedView> views;
  views.reserve(depths.size());
  for (size_t k = 0; k < depths.size(); ++k) {
    views.push_back(BackProjectDepth(depths[k], calibration.kinects[k].intrinsics, options.min_depth_m,
                                     options.max_depth_m));
  }
  const double back_projection_ms = MsSince(start);
  FrameReport local_report;
  FrameReport& stats = report ? *report : local_report;
  auto candidates = ReconstructFrame(views, calibration, options, &stats);
  stats.back_projection_ms += back_projection_ms;
  return candidates;
}

void MatchLabels(std::vector<FrameCandidate>* candidates, const std::vector<FrameLabel>& labels,
                 const std::string& sample_id, const ReconstructOptions& options) {
  // Every (candidate, label) pair whose footprint test passes; each label then goes to at most one
  // candidate — the largest — so a split cluster leaves its smaller parts as remnants.
  struct Pair {
    size_t candidate;
    size_t label;
    size_t points;
    double distance_m;
  };
  std::vector<Pair> pairs;
  for (size_t c = 0; c < candidates->size(); ++c) {
    const auto& points = (*candidates)[c].cpc.points_in_world;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& point : points) centroid += point.head<2>().cast<double>();
    if (!points.empty()) centroid /= static_cast<double>(points.size());
    for (size_t l = 0; l < labels.size(); ++l) {
      const FrameLabel& label = labels[l];
      if (label.label_class != "human" && label.label_class != "object") continue;
      const double distance_m = (centroid - Eigen::Vector2d(label.x_m, label.y_m)).norm();
      if (distance_m <= label.radius_m + options.label_margin_m) {
        pairs.push_back({c, l, points.size(), distance_m});
      }
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.points != b.points ? a.points > b.points : a.distance_m < b.distance_m;
  });
  std::vector<const FrameLabel*> label_of(candidates->size(), nullptr);
  std::vector<char> label_used(labels.size(), 0);
  for (const Pair& pair : pairs) {
    if (label_of[pair.candidate] || label_used[pair.label]) continue;
    label_of[pair.candidate] = &labels[pair.label];
    label_used[pair.label] = 1;
  }
  for (size_t c = 0; c < candidates->size(); ++c) {
    const FrameLabel* best = label_of[c];
    auto apply = [&](Candidate& target) {
      target.sample_id = sample_id;
      target.label = -1;
      target.subject.clear();
      target.frontal_deg = NAN;
      if (!best) return;
      target.label = best->label_class == "human" ? 1 : 0;
      target.subject = best->subject;
      target.frontal_deg = static_cast<float>(best->frontal_deg);
    };
    apply((*candidates)[c].cpc);
    for (Candidate& view : (*candidates)[c].views) apply(view);
  }
}

}  // namespace cylhon
