// Plane removal (RANSAC), Euclidean clustering and the planarity test, with PCL.
#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_parallel_plane.h>
#include <pcl/sample_consensus/sac_model_perpendicular_plane.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "core/parallel.h"
#include "cpc/plane_inliers.h"
#include "cpc/reconstruct.h"
#include "cpc/stages.h"

namespace cylhon {
namespace {

constexpr double kPi = 3.14159265358979323846;

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const std::vector<Eigen::Vector3f>& points,
                                          size_t stride) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size() / stride + 1);
  for (size_t i = 0; i < points.size(); i += stride) {
    cloud->push_back(pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z()));
  }
  return cloud;
}

// A PCL plane model (plain, perpendicular or parallel to an axis) whose inlier count is
// PlaneInlierCounter's (a third of a frame went to PCL's); the model's validity test (the axis
// constraint) comes first, as in PCL.
template <typename Model>
class FastCountModel : public Model {
 public:
  explicit FastCountModel(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud)
      : Model(cloud, false),
        counter_(cloud->empty() ? nullptr : &(*cloud)[0].x, cloud->size(),
                 sizeof(pcl::PointXYZ) / sizeof(float)) {}
  std::size_t countWithinDistance(const Eigen::VectorXf& model_coefficients,
                                  const double threshold) const override {
    if (!this->isModelValid(model_coefficients)) return 0;
    return counter_.Count(model_coefficients.data(), threshold);
  }

 private:
  PlaneInlierCounter counter_;
};

// A FastCountModel of an axis-constrained family: its plane's normal within `tolerance_deg` of
// `up` (perpendicular) or of ⊥ `up` (parallel), as SACSegmentation sets it up.
template <typename Model>
pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr AxisModel(
    const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& samples, const Eigen::Vector3d& up,
    double tolerance_deg) {
  auto* model = new FastCountModel<Model>(samples);
  model->setAxis(up.normalized().cast<float>());
  model->setEpsAngle(tolerance_deg * kPi / 180.0);
  return pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr(model);
}

std::vector<int> InliersOf(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector4d& plane,
                           double distance_m) {
  const Eigen::Vector3f normal = plane.head<3>().cast<float>();
  const float offset = static_cast<float>(plane[3]);
  const float threshold = static_cast<float>(distance_m);
  std::vector<int> inliers;
  for (size_t i = 0; i < points.size(); ++i) {
    if (std::abs(normal.dot(points[i]) + offset) <= threshold)
      inliers.push_back(static_cast<int>(i));
  }
  return inliers;
}

}  // namespace

std::optional<PlaneFit> FitPlane(const std::vector<Eigen::Vector3f>& points, PlaneFamily family,
                                 const Eigen::Vector3d& up, double axis_tolerance_deg,
                                 double distance_m, const ReconstructOptions& options) {
  if (points.size() < 3) return std::nullopt;
  const size_t max_samples = static_cast<size_t>(std::max(options.ransac_max_samples, 3));
  const size_t stride = (points.size() + max_samples - 1) / max_samples;
  const auto samples = ToPcl(points, std::max<size_t>(stride, 1));
  if (samples->size() < 3) return std::nullopt;
  // "RANSAC found no model" is an expected outcome here (no plane left), not worth PCL's stderr
  // line.
  static const bool kQuiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)kQuiet;

  // pcl::SACSegmentation::segment's steps (RANSAC, then the refit on the inliers and their
  // reselection), with the models above; PCL seeds the models' sampling with a constant.
  pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr model;
  if (family == PlaneFamily::kAny) {
    model.reset(new FastCountModel<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(samples));
  } else if (family == PlaneFamily::kHorizontal) {
    // PERPENDICULAR_PLANE: the plane is perpendicular to the axis (its normal ∥ up, a floor).
    model = AxisModel<pcl::SampleConsensusModelPerpendicularPlane<pcl::PointXYZ>>(
        samples, up, axis_tolerance_deg);
  } else {
    // PARALLEL_PLANE: the plane contains the axis direction (its normal ⊥ up, a wall).
    model = AxisModel<pcl::SampleConsensusModelParallelPlane<pcl::PointXYZ>>(samples, up,
                                                                             axis_tolerance_deg);
  }
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, distance_m);
  ransac.setProbability(0.99);  // SACSegmentation's default
  ransac.setMaxIterations(options.ransac_iterations);
  if (!ransac.computeModel(0)) return std::nullopt;
  pcl::Indices sample_inliers;
  ransac.getInliers(sample_inliers);
  Eigen::VectorXf raw(4), refined(4);
  ransac.getModelCoefficients(raw);
  model->optimizeModelCoefficients(sample_inliers, raw, refined);
  model->selectWithinDistance(refined, distance_m, sample_inliers);
  if (sample_inliers.size() < 3) return std::nullopt;

  PlaneFit fit;
  fit.coefficients = Eigen::Vector4d(refined[0], refined[1], refined[2], refined[3]);
  const double norm = fit.coefficients.head<3>().norm();
  if (!(norm > 0)) return std::nullopt;
  fit.coefficients /= norm;
  fit.inliers = InliersOf(points, fit.coefficients, distance_m);
  return fit;
}

namespace {

// Percentile `q` (0..1) of `values` (reordered).
double Percentile(std::vector<double>* values, double q) {
  if (values->empty()) return 0;
  const size_t k = static_cast<size_t>(q * static_cast<double>(values->size() - 1) + 0.5);
  std::nth_element(values->begin(), values->begin() + static_cast<std::ptrdiff_t>(k),
                   values->end());
  return (*values)[k];
}

// Whether a plane found by the RANSAC loop is the room's structure (removed) or part of an object
// (kept): with floor_and_walls, a horizontal plane is the floor only at floor height (a table top
// or a seat is not), and a vertical plane is a wall only when its inliers span wall_min_width_m
// along it (a fridge's or a wardrobe's front does not). `any` removes every plane (no structure
// test).
bool IsStructure(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& pool,
                 const PlaneFit& fit, const ReconstructOptions& options, std::string* why) {
  if (options.plane_model == PlaneModel::kAny) return true;
  const Eigen::Vector3d normal = fit.coefficients.head<3>();
  char text[160];
  if (std::abs(normal.z()) > 0.5) {  // horizontal: n·x + d = 0 at height z = -d / n_z
    const double height_m = -fit.coefficients[3] / normal.z();
    std::snprintf(text, sizeof(text), "horizontal plane at %.2f m", height_m);
    *why = text;
    return std::abs(height_m) <= options.floor_max_height_m;
  }
  const Eigen::Vector3d along = Eigen::Vector3d::UnitZ().cross(normal).normalized();
  std::vector<double> positions;
  positions.reserve(fit.inliers.size());
  for (int inlier : fit.inliers)
    positions.push_back(along.dot(points[pool[inlier]].cast<double>()));
  const double width_m = Percentile(&positions, 0.98) - Percentile(&positions, 0.02);
  std::snprintf(text, sizeof(text), "vertical plane %.2f m wide", width_m);
  *why = text;
  return width_m >= options.wall_min_width_m;
}

}  // namespace

OrientedCloud RemovePlanes(const OrientedCloud& cloud, const ReconstructOptions& options,
                           int* planes_removed, int threads) {
  const Eigen::Vector3d up_in_world = Eigen::Vector3d::UnitZ();
  // `pool` holds the points still searched; a plane that is not structure leaves the pool (so the
  // next search finds another plane) but its points stay in the cloud.
  std::vector<int> pool(cloud.size());
  std::iota(pool.begin(), pool.end(), 0);
  std::vector<char> removed_point(cloud.size(), 0);
  int removed = 0, kept = 0;
  while (removed < options.max_planes && kept < options.max_planes && pool.size() >= 3) {
    std::vector<Eigen::Vector3f> pool_points;
    pool_points.reserve(pool.size());
    for (int index : pool) pool_points.push_back(cloud.points[index]);
    const std::vector<PlaneFamily> families =
        options.plane_model == PlaneModel::kAny
            ? std::vector<PlaneFamily>{PlaneFamily::kAny}
            : std::vector<PlaneFamily>{PlaneFamily::kHorizontal, PlaneFamily::kVertical};
    std::vector<std::optional<PlaneFit>> fits(families.size());
    ParallelFor(families.size(), threads, [&](size_t f) {
      fits[f] = FitPlane(pool_points, families[f], up_in_world, options.plane_axis_tolerance_deg,
                         options.plane_distance_m, options);
    });
    std::optional<PlaneFit> best;
    for (auto& fit : fits) {
      if (fit && (!best || fit->inliers.size() > best->inliers.size())) best = std::move(fit);
    }
    if (!best || static_cast<int>(best->inliers.size()) < options.plane_min_points) break;
    std::string why;
    const bool structure = IsStructure(cloud.points, pool, *best, options, &why);
    spdlog::debug("{} with {} points: {}", why, best->inliers.size(),
                  structure ? "removed" : "kept (not floor or wall)");
    std::vector<char> is_inlier(pool.size(), 0);
    for (int inlier : best->inliers) is_inlier[inlier] = 1;
    std::vector<int> rest;
    rest.reserve(pool.size() - best->inliers.size());
    for (size_t i = 0; i < pool.size(); ++i) {
      if (!is_inlier[i]) {
        rest.push_back(pool[i]);
      } else if (structure) {
        removed_point[pool[i]] = 1;
      }
    }
    pool = std::move(rest);
    ++(structure ? removed : kept);
  }
  std::vector<int> keep;
  keep.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!removed_point[i]) keep.push_back(static_cast<int>(i));
  }
  if (planes_removed) *planes_removed = removed;
  return cloud.Select(keep);
}

namespace {

// Union-find with path halving; the root of a set is its smallest index (the components' order
// does not depend on it: RadiusComponents reads them off in point order).
int FindRoot(std::vector<int>* parent, int i) {
  while ((*parent)[i] != i) {
    (*parent)[i] = (*parent)[(*parent)[i]];
    i = (*parent)[i];
  }
  return i;
}

// The connected components of "within `tolerance` of each other" — what
// pcl::EuclideanClusterExtraction returns, in its order: each component's indices ascending, the
// components in the order of their smallest index, then PCL's own sort by size (std::sort over the
// reversed sequence; equal sizes keep the order that sort gives them). Neighbours are searched in a
// grid of cells a little larger than the tolerance (each cell against itself and its 13 following
// neighbours, so every pair once), so no k-d tree, octree or table of cells is built; the distance
// test is PCL's octree's (float squared norm against the squared tolerance in double).
std::vector<std::vector<int>> RadiusComponents(const std::vector<Eigen::Vector3f>& points,
                                               double tolerance_m, int threads) {
  std::vector<std::vector<int>> components;
  const int n = static_cast<int>(points.size());
  if (n == 0) return components;
  const double squared_tolerance = double(float(tolerance_m)) * double(float(tolerance_m));
  const double cell_m = tolerance_m * (1 + 1e-6);
  Eigen::Vector3f low = points.front(), high = points.front();
  for (const auto& point : points) {
    low = low.cwiseMin(point);
    high = high.cwiseMax(point);
  }
  const auto cell_of = [&](float value, float origin) {
    return static_cast<int>(std::floor((double(value) - double(origin)) / cell_m));
  };
  const int nx = cell_of(high.x(), low.x()) + 1, ny = cell_of(high.y(), low.y()) + 1,
            nz = cell_of(high.z(), low.z()) + 1;
  // The points sorted by cell, so each occupied cell is one run of `sorted`.
  std::vector<std::pair<int64_t, int>> sorted(n);  // (cell, point)
  for (int i = 0; i < n; ++i) {
    sorted[i] = {
        (int64_t(cell_of(points[i].z(), low.z())) * ny + cell_of(points[i].y(), low.y())) * nx +
            cell_of(points[i].x(), low.x()),
        i};
  }
  std::sort(sorted.begin(), sorted.end());

  // Every pair within the tolerance, visited once: within a cell, and between a cell and its 13
  // neighbours that follow it (z, then y, then x). The sets are of slots of `sorted` (a cell's
  // points side by side in memory); the components are then read off point by point.
  std::vector<Eigen::Vector3f> at_slot(n);
  std::vector<int> slot_of_point(n);
  for (int slot = 0; slot < n; ++slot) {
    at_slot[slot] = points[sorted[slot].second];
    slot_of_point[sorted[slot].second] = slot;
  }
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto close = [&](int a, int b) {
    const Eigen::Vector3f d = at_slot[b] - at_slot[a];
    const float squared = (d.x() * d.x() + d.y() * d.y()) + d.z() * d.z();
    return squared <= squared_tolerance;
  };
  // The cells in `parts` runs of whole cells, one per task. A task unites the close pairs whose
  // slots both lie in its run (so it writes only its run's part of `parent`) and keeps those that
  // reach into a later run; these are united after all the tasks. The sets, so the components,
  // are those of visiting every pair in order.
  const int parts = std::max(1, std::min(threads, n / 2048));
  std::vector<int> part_begin(parts + 1, n);
  for (int p = 0; p < parts; ++p) {
    int slot = static_cast<int>(int64_t(n) * p / parts);
    while (slot > 0 && slot < n && sorted[slot].first == sorted[slot - 1].first) ++slot;
    part_begin[p] = slot;
  }
  std::vector<std::vector<std::pair<int, int>>> reaching(parts);
  // a's root is kept while a meets the points of a run [b, b_end): most close pairs are in one set
  // already, and then cost one root look-up instead of two.
  const auto link = [&parent](int root_a, int b) {
    const int root_b = FindRoot(&parent, b);
    if (root_b == root_a) return root_a;
    if (root_a < root_b) {
      parent[root_b] = root_a;
      return root_a;
    }
    parent[root_a] = root_b;
    return root_b;
  };
  ParallelFor(parts, threads, [&](size_t p) {
    const int begin = part_begin[p], part_end = part_begin[p + 1];
    const auto unite_close = [&](int a, int b, int b_end) {
      int root_a = FindRoot(&parent, a);
      for (; b < b_end; ++b) {
        if (!close(a, b)) continue;
        if (b >= part_end) {
          reaching[p].emplace_back(a, b);
        } else {
          root_a = link(root_a, b);
        }
      }
    };
    // The 13 following neighbours of cell (x, y, z) lie in five rows of cells: (x + 1) of its own
    // row, x − 1 .. x + 1 of the rows (y + 1, z) and (y − 1 .. y + 1, z + 1). Visiting the cells in
    // order, each row's cells come in increasing order too, so one cursor per row walks `sorted`
    // forward from the run's start (no table over the bounding box's cells, whose look-ups missed
    // the cache).
    struct Row {
      int64_t dy, dz;
      int cursor;
    };
    Row rows[] = {{0, 0, begin}, {1, 0, begin}, {-1, 1, begin}, {0, 1, begin}, {1, 1, begin}};
    for (int first = begin; first < part_end;) {
      const int64_t cell = sorted[first].first;
      int end = first;
      while (end < n && sorted[end].first == cell) ++end;
      for (int a = first; a < end; ++a) unite_close(a, a + 1, end);
      const int64_t x = cell % nx, y = (cell / nx) % ny, z = cell / (int64_t(nx) * ny);
      for (Row& row : rows) {
        if (z + row.dz >= nz || y + row.dy < 0 || y + row.dy >= ny) continue;
        const int64_t base = cell + row.dz * int64_t(nx) * ny + row.dy * nx;
        const int64_t low_cell =
            row.dy == 0 && row.dz == 0 ? base + 1 : base - std::min<int64_t>(x, 1);
        const int64_t high_cell = base + std::min<int64_t>(nx - 1 - x, 1);
        if (low_cell > high_cell) continue;
        int& cursor = row.cursor;
        while (cursor < n && sorted[cursor].first < low_cell) ++cursor;
        int other_end = cursor;
        while (other_end < n && sorted[other_end].first <= high_cell) ++other_end;
        for (int a = first; a < end; ++a) unite_close(a, cursor, other_end);
      }
      first = end;
    }
  });
  for (const auto& pairs : reaching) {
    for (const auto& [a, b] : pairs) link(FindRoot(&parent, a), b);
  }
  std::vector<int> component_of_root(n, -1);
  for (int i = 0; i < n; ++i) {
    const int root = FindRoot(&parent, slot_of_point[i]);
    if (component_of_root[root] < 0) {
      component_of_root[root] = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[component_of_root[root]].push_back(i);
  }
  std::sort(
      components.rbegin(), components.rend(),
      [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() < b.size(); });
  return components;
}

}  // namespace

std::vector<std::vector<int>> EuclideanClusters(const std::vector<Eigen::Vector3f>& points,
                                                const ReconstructOptions& options, int threads) {
  std::vector<std::vector<int>> clusters;
  if (points.empty()) return clusters;
  // Dense surfaces make every radius search return many neighbours: cluster the centroids of voxels
  // of half the tolerance instead (a point is then within tolerance ± one voxel diagonal of its
  // neighbours' voxels), and give every point its voxel's cluster.
  OrientedCloud cloud;
  cloud.points = points;
  cloud.normals.assign(points.size(), Eigen::Vector3f::UnitZ());
  cloud.kinect.assign(points.size(), 0);
  std::vector<int> voxel_of_point;
  const OrientedCloud voxels =
      VoxelDownsample(cloud, options.cluster_tolerance_m / 2, &voxel_of_point);
  const std::vector<std::vector<int>> found =
      RadiusComponents(voxels.points, options.cluster_tolerance_m, threads);
  std::vector<int> cluster_of_voxel(voxels.size(), -1);
  for (size_t c = 0; c < found.size(); ++c) {
    for (int voxel : found[c]) cluster_of_voxel[voxel] = static_cast<int>(c);
  }
  std::vector<std::vector<int>> members(found.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const int voxel = voxel_of_point[i];
    if (voxel >= 0 && cluster_of_voxel[voxel] >= 0) {
      members[cluster_of_voxel[voxel]].push_back(static_cast<int>(i));
    }
  }
  if (options.merge_stacked_clusters)
    members = MergeStackedClusters(points, std::move(members), options);
  for (auto& indices : members) {
    const int size = static_cast<int>(indices.size());
    if (size >= options.cluster_min_points && size <= options.cluster_max_points) {
      clusters.push_back(std::move(indices));
    }
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

Planarity PlanarityOf(const std::vector<Eigen::Vector3f>& points,
                      const ReconstructOptions& options) {
  Planarity planarity;
  if (points.size() < 3) return planarity;
  const auto fit = FitPlane(points, PlaneFamily::kAny, Eigen::Vector3d::UnitZ(), 0.0,
                            options.cluster_plane_distance_m, options);
  if (!fit) return planarity;
  planarity.ratio = static_cast<double>(fit->inliers.size()) / points.size();
  const Eigen::Vector3f normal = fit->coefficients.head<3>().cast<float>();
  const float offset = static_cast<float>(fit->coefficients[3]);
  std::vector<double> distances;
  distances.reserve(points.size());
  for (const auto& point : points) distances.push_back(normal.dot(point) + offset);
  planarity.thickness_m = Percentile(&distances, 0.995) - Percentile(&distances, 0.005);
  return planarity;
}

bool Planarity::IsPlanar(const ReconstructOptions& options) const {
  return ratio > options.max_planar_ratio && thickness_m <= options.planar_max_thickness_m;
}

Rigid3 EstimateFloorAlignment(const std::vector<Eigen::Vector3f>& points_in_world,
                              const Eigen::Vector3d& up_guess,
                              const Eigen::Vector3d& viewer_in_world,
                              const ReconstructOptions& options) {
  // The floor may hold a small share of the points and a wrong plane misplaces everything: search
  // it harder than the planes removed later.
  ReconstructOptions floor_search = options;
  floor_search.ransac_iterations = 10 * options.ransac_iterations;
  floor_search.ransac_max_samples = 4 * options.ransac_max_samples;
  const auto fit = FitPlane(points_in_world, PlaneFamily::kHorizontal, up_guess,
                            options.floor_max_tilt_deg, options.plane_distance_m, floor_search);
  if (!fit || fit->inliers.size() < 3) {
    throw Error("floor estimate: no plane within " + std::to_string(options.floor_max_tilt_deg) +
                " deg of horizontal (reconstruct.floor_max_tilt_deg)");
  }
  Eigen::Vector3d normal = fit->coefficients.head<3>();
  double offset = fit->coefficients[3];
  if (normal.dot(viewer_in_world) + offset < 0) {  // z up: the viewer is above the floor
    normal = -normal;
    offset = -offset;
  }
  // aligned_from_world maps the floor's normal to z and the floor to z = 0:
  // z' = n·p + d for every point p, so translation = (0, 0, d).
  const Eigen::Quaterniond rotation =
      Eigen::Quaterniond::FromTwoVectors(normal, Eigen::Vector3d::UnitZ());
  return Rigid3(rotation, Eigen::Vector3d(0, 0, offset));
}

}  // namespace cylhon
