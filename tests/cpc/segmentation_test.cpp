// The candidate-extraction rules between the CPC and the candidates: which RANSAC planes are
// the room's structure, which clusters are one object in pieces (stacked fragments), which are planar
// remnants, and the normals of points the integral images leave undefined (depth edges, thin parts).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/octree.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>

#include "cpc/stages.h"

namespace cylhon {
namespace {

using Points = std::vector<Eigen::Vector3f>;

// Points spread uniformly (seeded) in an axis-aligned box.
void AddBox(Points* points, const Eigen::Vector3f& min_corner, const Eigen::Vector3f& max_corner,
            int count, std::mt19937* rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3f t(unit(*rng), unit(*rng), unit(*rng));
    points->push_back(min_corner + t.cwiseProduct(max_corner - min_corner));
  }
}

// A vertical column of points (a person-like or leg-like part) of radius_m around (x, y).
void AddColumn(Points* points, float x, float y, float radius_m, float z_min, float z_max, int count,
               std::mt19937* rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < count; ++i) {
    const float angle = 6.2831853f * unit(*rng), r = radius_m * std::sqrt(unit(*rng));
    points->emplace_back(x + r * std::cos(angle), y + r * std::sin(angle),
                         z_min + (z_max - z_min) * unit(*rng));
  }
}

std::vector<int> Range(int begin, int end) {
  std::vector<int> indices;
  for (int i = begin; i < end; ++i) indices.push_back(i);
  return indices;
}

TEST(MergeStackedClusters, ATableTopAndItsLegsBecomeOneCluster) {
  std::mt19937 rng(1);
  Points points;
  std::vector<std::vector<int>> clusters;
  AddBox(&points, {-0.4f, -0.3f, 0.72f}, {0.4f, 0.3f, 0.75f}, 400, &rng);  // the top
  clusters.push_back(Range(0, 400));
  for (const auto& [x, y] : {std::pair{-0.35f, -0.25f}, {0.35f, -0.25f}, {-0.35f, 0.25f}, {0.35f, 0.25f}}) {
    const int begin = static_cast<int>(points.size());
    AddColumn(&points, x, y, 0.02f, 0.0f, 0.68f, 30, &rng);  // a leg, apart from the top
    clusters.push_back(Range(begin, static_cast<int>(points.size())));
  }
  const auto merged = MergeStackedClusters(points, clusters, ReconstructOptions());
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].size(), points.size());
}

TEST(MergeStackedClusters, PeopleSideBySideStayApartAndAHeadJoinsItsBody) {
  std::mt19937 rng(2);
  Points points;
  std::vector<std::vector<int>> clusters;
  AddColumn(&points, 0.0f, 0.0f, 0.22f, 0.0f, 1.5f, 800, &rng);  // body 1
  clusters.push_back(Range(0, 800));
  AddColumn(&points, 0.5f, 0.0f, 0.22f, 0.0f, 1.6f, 800, &rng);  // body 2, 0.5 m away
  clusters.push_back(Range(800, 1600));
  AddColumn(&points, 0.02f, 0.0f, 0.09f, 1.55f, 1.75f, 60, &rng);  // body 1's head, cut off
  clusters.push_back(Range(1600, 1660));
  const auto merged = MergeStackedClusters(points, clusters, ReconstructOptions());
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].size(), 860u);  // body 1 + head, largest first
  EXPECT_EQ(merged[1].size(), 800u);
  EXPECT_EQ(merged[1].front(), 800);  // body 2 untouched
}

TEST(MergeStackedClusters, JoinsNestAndDoNotCreepOutwards) {
  // Each fragment lies inside the previous one's footprint circle only when that circle has grown:
  // against the clusters as found, none of the outer ones is inside the body's.
  std::mt19937 rng(3);
  Points points;
  std::vector<std::vector<int>> clusters;
  AddColumn(&points, 0.0f, 0.0f, 0.25f, 0.0f, 1.0f, 500, &rng);
  clusters.push_back(Range(0, 500));
  for (int step = 1; step <= 4; ++step) {
    const int begin = static_cast<int>(points.size());
    AddColumn(&points, 0.2f * step, 0.0f, 0.08f, 1.0f + 0.1f * step, 1.05f + 0.1f * step, 40 - step, &rng);
    clusters.push_back(Range(begin, static_cast<int>(points.size())));
  }
  const auto merged = MergeStackedClusters(points, clusters, ReconstructOptions());
  // Only the first fragment (centre 0.2 m + radius 0.08 m < 0.25 m + margin) joins the body.
  ASSERT_EQ(merged.size(), 4u);
  EXPECT_EQ(merged[0].size(), 539u);
}

// EuclideanClusters' former code: PCL's EuclideanClusterExtraction with an octree on
// the half-tolerance voxels (the reference its grid search must reproduce exactly).
std::vector<std::vector<int>> PclEuclideanClusters(const Points& points,
                                                   const ReconstructOptions& options) {
  OrientedCloud cloud;
  cloud.points = points;
  cloud.normals.assign(points.size(), Eigen::Vector3f::UnitZ());
  cloud.kinect.assign(points.size(), 0);
  std::vector<int> voxel_of_point;
  const OrientedCloud voxels =
      VoxelDownsample(cloud, options.cluster_tolerance_m / 2, &voxel_of_point);
  pcl::PointCloud<pcl::PointXYZ>::Ptr voxel_cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& point : voxels.points) voxel_cloud->push_back({point.x(), point.y(), point.z()});
  pcl::search::Search<pcl::PointXYZ>::Ptr tree(
      new pcl::search::Octree<pcl::PointXYZ>(options.cluster_tolerance_m));
  tree->setInputCloud(voxel_cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(options.cluster_tolerance_m);
  extraction.setMinClusterSize(1);
  extraction.setMaxClusterSize(std::numeric_limits<int>::max());
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(voxel_cloud);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  std::vector<int> cluster_of_voxel(voxels.size(), -1);
  for (size_t c = 0; c < found.size(); ++c) {
    for (int voxel : found[c].indices) cluster_of_voxel[voxel] = static_cast<int>(c);
  }
  std::vector<std::vector<int>> members(found.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const int voxel = voxel_of_point[i];
    if (voxel >= 0 && cluster_of_voxel[voxel] >= 0) members[cluster_of_voxel[voxel]].push_back(int(i));
  }
  if (options.merge_stacked_clusters) members = MergeStackedClusters(points, std::move(members), options);
  std::vector<std::vector<int>> clusters;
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

TEST(EuclideanClusters, TheGridSearchGivesPclsClustersInPclsOrder) {
  // Scenes of columns and boxes at random gaps around the tolerance, some touching, plus loose
  // points (small clusters of equal sizes test the order of ties); several tolerances.
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> place(-2.0f, 2.0f), size(0.05f, 0.6f);
    Points points;
    for (int part = 0; part < 8; ++part) {
      const float x = place(rng), y = place(rng);
      if (part % 2 == 0) {
        AddColumn(&points, x, y, 0.5f * size(rng), 0.0f, 1.0f + size(rng), 1500, &rng);
      } else {
        const Eigen::Vector3f corner(x, y, 0.5f * size(rng));
        AddBox(&points, corner, corner + Eigen::Vector3f(size(rng), size(rng), size(rng)), 800,
               &rng);
      }
    }
    for (int loose = 0; loose < 300; ++loose) points.emplace_back(place(rng), place(rng), 0.1f * place(rng) + 1);
    ReconstructOptions options;
    options.cluster_min_points = 1;
    options.cluster_tolerance_m = 0.02 + 0.01 * (seed % 5);
    options.merge_stacked_clusters = seed % 3 != 0;
    const auto expected = PclEuclideanClusters(points, options);
    ASSERT_GT(expected.size(), 8u);
    // With threads, the grid's cells are split into runs, one per thread (2048 voxels or more
    // each): the same clusters.
    for (int threads : {1, 2, 3, 8})
      EXPECT_EQ(EuclideanClusters(points, options, threads), expected)
          << "seed " << seed << ", " << threads << " threads";
  }
}

// FitPlane as it was: pcl::SACSegmentation on the same spread samples, the coefficients
// normalised, the inliers counted on every point.
std::optional<PlaneFit> SacSegmentationFit(const Points& points, PlaneFamily family,
                                           const Eigen::Vector3d& up, double tolerance_deg,
                                           double distance_m, const ReconstructOptions& options) {
  const size_t max_samples = static_cast<size_t>(options.ransac_max_samples);
  const size_t stride = std::max<size_t>((points.size() + max_samples - 1) / max_samples, 1);
  pcl::PointCloud<pcl::PointXYZ>::Ptr samples(new pcl::PointCloud<pcl::PointXYZ>);
  for (size_t i = 0; i < points.size(); i += stride)
    samples->push_back(pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z()));
  pcl::SACSegmentation<pcl::PointXYZ> segmentation;
  segmentation.setOptimizeCoefficients(true);
  segmentation.setMethodType(pcl::SAC_RANSAC);
  segmentation.setDistanceThreshold(distance_m);
  segmentation.setMaxIterations(options.ransac_iterations);
  if (family == PlaneFamily::kAny) {
    segmentation.setModelType(pcl::SACMODEL_PLANE);
  } else {
    segmentation.setModelType(family == PlaneFamily::kHorizontal ? pcl::SACMODEL_PERPENDICULAR_PLANE
                                                                 : pcl::SACMODEL_PARALLEL_PLANE);
    segmentation.setAxis(up.normalized().cast<float>());
    segmentation.setEpsAngle(tolerance_deg * M_PI / 180.0);
  }
  segmentation.setInputCloud(samples);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  segmentation.segment(inliers, coefficients);
  if (inliers.indices.size() < 3 || coefficients.values.size() != 4) return std::nullopt;
  PlaneFit fit;
  fit.coefficients = Eigen::Vector4d(coefficients.values[0], coefficients.values[1],
                                     coefficients.values[2], coefficients.values[3]);
  fit.coefficients /= fit.coefficients.head<3>().norm();
  const Eigen::Vector3f normal = fit.coefficients.head<3>().cast<float>();
  const float offset = static_cast<float>(fit.coefficients[3]);
  for (size_t i = 0; i < points.size(); ++i)
    if (std::abs(normal.dot(points[i]) + offset) <= static_cast<float>(distance_m))
      fit.inliers.push_back(static_cast<int>(i));
  return fit;
}

TEST(FitPlane, IsPclsSacSegmentationBitForBit) {
  // FitPlane runs PCL's RANSAC with its own inlier count (the SSE2 form of PCL's arithmetic): the
  // same planes and inliers, bit for bit, for every family, on noisy rooms of several sizes
  // (point counts not multiples of 4, below and above ransac_max_samples) and thresholds that
  // floats do not hold exactly.
  int found = 0;
  for (uint32_t seed = 1; seed <= 24; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, 0.004f + 0.002f * (seed % 4));
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    Points points;
    const int floor = 800 + 977 * (seed % 7), wall = 300 + 411 * (seed % 5);
    for (int i = 0; i < floor; ++i) points.emplace_back(4 * unit(rng) - 2, 4 * unit(rng) - 2, noise(rng));
    for (int i = 0; i < wall; ++i) points.emplace_back(2 + noise(rng), 4 * unit(rng) - 2, 2.5f * unit(rng));
    AddColumn(&points, 0.3f, -0.2f, 0.2f, 0.0f, 1.7f, 500 + 13 * static_cast<int>(seed), &rng);
    AddBox(&points, {-1.2f, 0.4f, 0.0f}, {-0.6f, 0.9f, 0.8f}, 700, &rng);
    ReconstructOptions options;
    options.ransac_iterations = 50 + 25 * static_cast<int>(seed % 6);
    options.ransac_max_samples = seed % 2 ? 1000 : 100000;
    const double distance_m = seed % 3 == 0 ? 0.03 : (seed % 3 == 1 ? 0.02 : 0.0123);
    const Eigen::Vector3d up = Eigen::Vector3d(0.02 * (seed % 3), -0.01 * (seed % 2), 1).normalized();
    for (const PlaneFamily family : {PlaneFamily::kAny, PlaneFamily::kHorizontal, PlaneFamily::kVertical}) {
      const auto expected = SacSegmentationFit(points, family, up, 10.0, distance_m, options);
      const auto fit = FitPlane(points, family, up, 10.0, distance_m, options);
      ASSERT_EQ(fit.has_value(), expected.has_value()) << "seed " << seed;
      if (!expected) continue;
      ++found;
      for (int k = 0; k < 4; ++k)
        EXPECT_EQ(fit->coefficients[k], expected->coefficients[k]) << "seed " << seed << " k " << k;
      EXPECT_EQ(fit->inliers, expected->inliers) << "seed " << seed;
    }
  }
  EXPECT_GE(found, 60);  // of 72 searches: the test compares planes, not two failures
}

TEST(RemovePlanes, FloorAndWallsGoFurnitureStays) {
  std::mt19937 rng(4);
  OrientedCloud cloud;
  AddBox(&cloud.points, {-2.0f, -2.0f, -0.005f}, {2.0f, 2.0f, 0.005f}, 6000, &rng);   // floor
  AddBox(&cloud.points, {-2.0f, 1.995f, 0.05f}, {2.0f, 2.005f, 2.5f}, 5000, &rng);    // a wall, 4 m
  AddBox(&cloud.points, {-0.6f, -0.4f, 0.745f}, {0.6f, 0.4f, 0.755f}, 3000, &rng);    // table top
  AddBox(&cloud.points, {0.995f, -0.3f, 0.05f}, {1.005f, 0.3f, 1.8f}, 2500, &rng);    // a fridge door
  cloud.normals.assign(cloud.points.size(), Eigen::Vector3f::UnitZ());
  cloud.kinect.assign(cloud.points.size(), 0);
  ReconstructOptions options;
  options.plane_min_points = 2000;
  options.plane_distance_m = 0.02;
  options.ransac_iterations = 500;
  int removed = 0;
  const OrientedCloud remaining = RemovePlanes(cloud, options, &removed);
  EXPECT_EQ(removed, 2);
  int table = 0, door = 0, structure = 0;
  for (const auto& point : remaining.points) {
    if (point.z() > 0.7f && point.z() < 0.8f && std::abs(point.y()) < 0.41f && std::abs(point.x()) < 0.61f) {
      ++table;
    } else if (std::abs(point.x() - 1.0f) < 0.01f && std::abs(point.y()) <= 0.3f) {
      ++door;
    } else {
      ++structure;
    }
  }
  EXPECT_EQ(table, 3000);
  EXPECT_EQ(door, 2500);
  // Floor and wall points near the kept furniture may be counted there; almost none are left.
  EXPECT_LT(structure, 50);

  options.plane_model = PlaneModel::kAny;  // every plane is removed, furniture too
  EXPECT_LT(RemovePlanes(cloud, options, &removed).size(), 200u);
  EXPECT_EQ(removed, 4);
}

TEST(Planarity, AThinBoardIsPlanarASeatOnLegsIsNot) {
  std::mt19937 rng(5);
  ReconstructOptions options;
  Points board;
  AddBox(&board, {-0.3f, 0.0f, 0.2f}, {0.3f, 0.01f, 1.2f}, 500, &rng);
  const Planarity flat = PlanarityOf(board, options);
  EXPECT_GT(flat.ratio, 0.95);
  EXPECT_LT(flat.thickness_m, 0.03);
  EXPECT_TRUE(flat.IsPlanar(options));

  Points stool;
  AddBox(&stool, {-0.2f, -0.2f, 0.74f}, {0.2f, 0.2f, 0.76f}, 480, &rng);  // the seat
  for (const auto& [x, y] : {std::pair{-0.17f, -0.17f}, {0.17f, -0.17f}, {-0.17f, 0.17f}, {0.17f, 0.17f}}) {
    AddColumn(&stool, x, y, 0.015f, 0.0f, 0.73f, 8, &rng);
  }
  const Planarity seat = PlanarityOf(stool, options);
  EXPECT_GT(seat.ratio, options.max_planar_ratio);  // the seat dominates...
  EXPECT_GT(seat.thickness_m, 0.5);                 // ...but the legs reach the floor
  EXPECT_FALSE(seat.IsPlanar(options));
}

// A view of a vertical pole one pixel wide at 2 m (nothing behind it within range).
OrganizedView PoleView(int width, int height) {
  OrganizedView view;
  view.width = width;
  view.height = height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  view.points_in_camera.assign(static_cast<size_t>(width) * height, Eigen::Vector3f::Constant(nan));
  const Intrinsics intrinsics;
  for (int v = 0; v < height; ++v) {
    const int u = width / 2;
    const double z = 2.0;
    view.points_in_camera[static_cast<size_t>(v) * width + u] =
        Eigen::Vector3f(static_cast<float>((u - width / 2.0) * z / intrinsics.fx),
                        static_cast<float>((v - height / 2.0) * z / intrinsics.fy), static_cast<float>(z));
  }
  return view;
}

TEST(EdgeNormals, APoleOnePixelWideKeepsItsPointsWithNormalsAcrossIt) {
  const OrganizedView view = PoleView(40, 30);
  ReconstructOptions options;
  size_t degenerate = 0, fallbacks = 0;
  const OrientedCloud cloud = EstimateViewNormals(view, 0, options, &degenerate, &fallbacks);
  EXPECT_EQ(cloud.size(), 30u);
  EXPECT_EQ(fallbacks, 30u);
  EXPECT_EQ(degenerate, 0u);
  for (size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_NEAR(cloud.normals[i].norm(), 1.0f, 1e-4f);
    EXPECT_LT(std::abs(cloud.normals[i].y()), 1e-3f);             // perpendicular to the pole (y)
    EXPECT_GT(cloud.normals[i].dot(-cloud.points[i].normalized()), 0.99f);  // facing the sensor
  }

  options.edge_normals = false;  // integral images alone: no normal anywhere on the pole
  degenerate = fallbacks = 0;
  EXPECT_EQ(EstimateViewNormals(view, 0, options, &degenerate, &fallbacks).size(), 0u);
  EXPECT_EQ(degenerate, 30u);
  EXPECT_EQ(fallbacks, 0u);
}

TEST(EdgeNormals, ThePlaneBorderGetsThePlaneNormal) {
  // The integral images leave a border of the smoothing size undefined; the fallback's plane fit
  // gives those points the plane's normal.
  OrganizedView view;
  view.width = 32;
  view.height = 24;
  const Eigen::Vector3f normal = Eigen::Vector3f(-0.3f, 0.0f, 1.0f).normalized();  // of z = 1.5 + 0.3 x
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const float x = 0.01f * float(u - 16), y = 0.01f * float(v - 12);
      view.points_in_camera.emplace_back(x, y, 1.5f + 0.3f * x);
    }
  }
  ReconstructOptions options;
  size_t degenerate = 0, fallbacks = 0;
  const OrientedCloud cloud = EstimateViewNormals(view, 0, options, &degenerate, &fallbacks);
  EXPECT_EQ(cloud.size(), view.points_in_camera.size());
  EXPECT_GT(fallbacks, 0u);
  for (size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_GT(std::abs(cloud.normals[i].dot(normal)), 0.999f) << i;
  }
}

}  // namespace
}  // namespace cylhon
