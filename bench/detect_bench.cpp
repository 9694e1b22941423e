// The dense scan of one 3 × 640×480 frame (analytic room, two people and a box;
// cpc/synthetic_scene.h) at the default [scan] grid (0.1 m) and 4 hypotheses, against the cluster
// path's describe of the same frame's candidates. The scorer is a linear model (one dot product of
// D weights per row), i.e. the cost of a linear SVM; an RBF model costs that times its support
// vectors per row and is not measured here. Goal: the scan ≤ 100 ms on one core.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bench/bench_main.h"
#include "cpc/reconstruct.h"
#include "cpc/synthetic_scene.h"
#include "detect/scan.h"

namespace cylhon {
namespace {

struct Frame {
  Calibration calibration = RingOfKinects(3, 2.5, 2.2, Eigen::Vector3d(0, 0, 0.9));
  OrientedCloud remaining;  // after floor/wall removal
  std::vector<FrameCandidate> candidates;
  std::vector<float> weights;
  Frame() {
    SyntheticScene scene = SyntheticScene::Room(3.0);
    scene.cylinders.push_back({Eigen::Vector2d(0.3, -0.2), 0.2, 1.7});
    scene.cylinders.push_back({Eigen::Vector2d(-0.4, 0.6), 0.2, 1.6});
    scene.boxes.push_back({Eigen::Vector3d(-1.0, -1.0, 0.0), Eigen::Vector3d(-0.5, -0.5, 0.8)});
    std::vector<DepthImage> depths;
    for (size_t k = 0; k < calibration.kinects.size(); ++k) {
      depths.push_back(RenderDepth(scene, calibration.kinects[k], 8.0, 0.003, k + 1));
    }
    std::vector<OrganizedView> views;
    for (size_t k = 0; k < depths.size(); ++k) {
      views.push_back(BackProjectDepth(depths[k], calibration.kinects[k].intrinsics, 0.4, 6.0));
    }
    candidates = ReconstructFrame(views, calibration, ReconstructOptions(), nullptr, &remaining);
    std::mt19937 rng(1);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    weights.resize(DescriptorOptions().dimension());
    for (float& weight : weights) weight = normal(rng);
  }
  double Score(const float* row, int dimension) const {
    double sum = 0;
    for (int i = 0; i < dimension; ++i) sum += double(weights[i]) * row[i];
    return 1.0 / (1.0 + std::exp(-sum));
  }
};

const Frame& TheFrame() {
  static const Frame frame;
  return frame;
}

void BM_DenseScanOneFrame(benchmark::State& state) {
  const Frame& frame = TheFrame();
  const DescriptorOptions descriptor;
  ScanOptions scan;
  scan.grid_step_m = state.range(0) / 100.0;
  ScanStats stats;
  for (auto _ : state) {
    const auto found = ScanCloud(
        frame.remaining.points, frame.remaining.normals, descriptor, scan,
        [&frame](const float* row, int dimension) { return frame.Score(row, dimension); }, &stats);
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["points"] = static_cast<double>(stats.points);
  state.counters["grid_cells"] = static_cast<double>(stats.grid_cells);
  state.counters["scored_cells"] = static_cast<double>(stats.scored_cells);
  state.counters["points_gathered"] = static_cast<double>(stats.points_gathered);
}
BENCHMARK(BM_DenseScanOneFrame)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

// The cluster path on the same frame: each CPC candidate prepared once, described and scored per
// hypothesis (what cylhon describe + evaluate do per candidate).
void BM_ClusterDescribeOneFrame(benchmark::State& state) {
  const Frame& frame = TheFrame();
  const DescriptorOptions descriptor;
  const CylHon describer(descriptor);
  std::vector<float> row(describer.dimension());
  PreparedCloud prepared;
  for (auto _ : state) {
    double best = 0;
    for (const FrameCandidate& candidate : frame.candidates) {
      describer.Prepare(candidate.cpc.points_in_world, candidate.cpc.normals_in_world, &prepared);
      for (double hypothesis_deg : HypothesisAngles(descriptor)) {
        describer.Describe(prepared, hypothesis_deg, row.data());
        best = std::max(best, frame.Score(row.data(), describer.dimension()));
      }
    }
    benchmark::DoNotOptimize(best);
  }
  state.counters["candidates"] = static_cast<double>(frame.candidates.size());
}
BENCHMARK(BM_ClusterDescribeOneFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cylhon

CYLHON_BENCHMARK_MAIN()
