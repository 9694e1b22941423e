// The descriptor's cost on one human-like 20,000-point candidate with normals, beside the
// PCL global descriptors a user would otherwise pick (ESF, VFH with the given normals) and the cost
// of the normals themselves (PCL NormalEstimation, kNN). Goal: 4 hypotheses <= 1 ms and faster than
// ESF; the real-time goal: <= 0.5 ms.
//
//   ninja -C build descriptor_bench && build/descriptor_bench
#include <benchmark/benchmark.h>
#include <pcl/features/esf.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/vfh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <random>
#include <vector>

#include "bench/bench_main.h"
#include "core/rng.h"
#include "descriptor/descriptor.h"
#include "descriptor/reference.h"

namespace cylhon {
namespace {

constexpr int kPoints = 20000;

struct HumanCloud {
  std::vector<Eigen::Vector3f> points_in_world;
  std::vector<Eigen::Vector3f> normals_in_world;
};

// A standing person ~1.7 m tall facing +x at (0.4, -0.2): legs, torso, arms (vertical elliptic
// cylinders) and a head (sphere), sampled by surface area, with 5 mm position noise and noisy
// normals.
HumanCloud MakeHumanCloud() {
  struct Part {
    double centre_x, centre_y, z_low, z_high, semi_x, semi_y;  // a vertical elliptic cylinder
  };
  const std::vector<Part> parts = {
      {0.0, -0.10, 0.00, 0.90, 0.07, 0.07},                                       // legs
      {0.0, 0.10, 0.00, 0.90, 0.07, 0.07},  {0.0, 0.00, 0.90, 1.45, 0.11, 0.19},  // torso
      {0.0, -0.25, 0.80, 1.42, 0.04, 0.04},                                       // arms
      {0.0, 0.25, 0.80, 1.42, 0.04, 0.04},  {0.0, 0.00, 1.45, 1.52, 0.05, 0.05},  // neck
  };
  const Eigen::Vector3d head_centre(0.0, 0.0, 1.61);
  const double head_radius = 0.10;
  std::vector<double> areas;
  for (const Part& part : parts)
    areas.push_back(M_PI * (part.semi_x + part.semi_y) * (part.z_high - part.z_low));
  areas.push_back(4 * M_PI * head_radius * head_radius);

  Rng rng(SeedFor(1, "descriptor_bench"));
  std::discrete_distribution<int> which(areas.begin(), areas.end());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::Vector3d offset(0.4, -0.2, 0.0);
  HumanCloud cloud;
  while (static_cast<int>(cloud.points_in_world.size()) < kPoints) {
    const int part_index = which(rng);
    Eigen::Vector3d point, normal;
    if (part_index == static_cast<int>(parts.size())) {
      normal = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
      point = head_centre + head_radius * normal;
    } else {
      const Part& part = parts[part_index];
      const double angle = 2 * M_PI * unit(rng);
      point = Eigen::Vector3d(part.centre_x + part.semi_x * std::cos(angle),
                              part.centre_y + part.semi_y * std::sin(angle),
                              part.z_low + (part.z_high - part.z_low) * unit(rng));
      normal = Eigen::Vector3d(std::cos(angle) / part.semi_x, std::sin(angle) / part.semi_y, 0)
                   .normalized();
    }
    point += offset + 0.005 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    normal = (normal + 0.1 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng))).normalized();
    cloud.points_in_world.push_back(point.cast<float>());
    cloud.normals_in_world.push_back(normal.cast<float>());
  }
  return cloud;
}

const HumanCloud& Human() {
  static const HumanCloud cloud = MakeHumanCloud();
  return cloud;
}

// Per candidate: cylinder coordinates once, then every hypothesis in one pass (DescribeAll, as the
// callers do) or, with `each`, one Describe call per hypothesis (the same rows, bit for bit).
void CylHonHypotheses(benchmark::State& state, int hypotheses, bool each = false) {
  DescriptorOptions options;  // Table 1
  options.hypotheses = hypotheses;
  const CylHon describer(options);
  const std::vector<double> angles_deg = HypothesisAngles(options);
  std::vector<float> rows(angles_deg.size() * describer.dimension());
  PreparedCloud cloud;  // reused across candidates, as DescribeCandidates does
  for (auto _ : state) {
    describer.Prepare(Human().points_in_world, Human().normals_in_world, &cloud);
    if (each) {
      for (size_t k = 0; k < angles_deg.size(); ++k) {
        describer.Describe(cloud, angles_deg[k], rows.data() + k * describer.dimension());
      }
    } else {
      describer.DescribeAll(cloud, angles_deg, rows.data());
    }
    benchmark::DoNotOptimize(rows.data());
    benchmark::ClobberMemory();
  }
  state.counters["points"] = kPoints;
  state.counters["rows"] = static_cast<double>(angles_deg.size());
}

// Prepare alone (the per-cloud part of the above).
void BM_CylHON_Prepare(benchmark::State& state) {
  const CylHon describer{DescriptorOptions()};
  PreparedCloud cloud;
  for (auto _ : state) {
    describer.Prepare(Human().points_in_world, Human().normals_in_world, &cloud);
    benchmark::DoNotOptimize(cloud.world_sector.data());
    benchmark::ClobberMemory();
  }
}

void BM_CylHON_1hyp(benchmark::State& state) { CylHonHypotheses(state, 1); }
void BM_CylHON_4hyp(benchmark::State& state) { CylHonHypotheses(state, 4); }
void BM_CylHON_4hyp_DescribeEach(benchmark::State& state) { CylHonHypotheses(state, 4, true); }

// The plain implementation, for the same hypotheses (Arg = 1 or 4).
void BM_CylHON_Reference(benchmark::State& state) {
  DescriptorOptions options;
  options.hypotheses = static_cast<int>(state.range(0));
  const std::vector<double> angles_deg = HypothesisAngles(options);
  for (auto _ : state) {
    for (double angle_deg : angles_deg) {
      std::vector<float> row = ReferenceDescriptor(options, Human().points_in_world,
                                                   Human().normals_in_world, angle_deg);
      benchmark::DoNotOptimize(row.data());
    }
  }
}

pcl::PointCloud<pcl::PointXYZ>::Ptr PclPoints() {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const Eigen::Vector3f& point : Human().points_in_world) {
    cloud->push_back(pcl::PointXYZ(point.x(), point.y(), point.z()));
  }
  return cloud;
}

pcl::PointCloud<pcl::Normal>::Ptr PclNormals() {
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  for (const Eigen::Vector3f& normal : Human().normals_in_world) {
    normals->push_back(pcl::Normal(normal.x(), normal.y(), normal.z()));
  }
  return normals;
}

void BM_PCL_ESF(benchmark::State& state) {
  const auto points = PclPoints();
  pcl::ESFEstimation<pcl::PointXYZ, pcl::ESFSignature640> esf;
  esf.setInputCloud(points);
  pcl::PointCloud<pcl::ESFSignature640> signature;
  for (auto _ : state) {
    esf.compute(signature);
    benchmark::DoNotOptimize(signature.data());
  }
}

void BM_PCL_VFH(benchmark::State& state) {
  const auto points = PclPoints();
  const auto normals = PclNormals();
  pcl::VFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::VFHSignature308> vfh;
  vfh.setInputCloud(points);
  vfh.setInputNormals(normals);
  vfh.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  pcl::PointCloud<pcl::VFHSignature308> signature;
  for (auto _ : state) {
    vfh.compute(signature);
    benchmark::DoNotOptimize(signature.data());
  }
}

// What the normals the descriptor needs cost when estimated on the candidate alone (kNN, k = 10).
void BM_PCL_NormalEstimation_kNN10(benchmark::State& state) {
  const auto points = PclPoints();
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud(points);
  estimation.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  estimation.setKSearch(10);
  pcl::PointCloud<pcl::Normal> normals;
  for (auto _ : state) {
    estimation.compute(normals);
    benchmark::DoNotOptimize(normals.data());
  }
}

BENCHMARK(BM_CylHON_Prepare)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CylHON_1hyp)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CylHON_4hyp)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CylHON_4hyp_DescribeEach)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CylHON_Reference)->Arg(1)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PCL_ESF)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PCL_VFH)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PCL_NormalEstimation_kNN10)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cylhon

CYLHON_BENCHMARK_MAIN()
