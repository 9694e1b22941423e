// Reconstruction of one 3 × 640×480 frame (analytic room + person, cpc/synthetic_scene.h) with the time
// of each stage as counters; goal ≤ 100 ms per frame on one core at the default settings.
#include <benchmark/benchmark.h>

#include "bench/bench_main.h"
#include "cpc/reconstruct.h"
#include "cpc/stages.h"
#include "cpc/synthetic_scene.h"

namespace cylhon {
namespace {

struct Frame {
  Calibration calibration = RingOfKinects(3, 2.5, 2.2, Eigen::Vector3d(0, 0, 0.9));
  std::vector<DepthImage> depths;
  Frame() {
    SyntheticScene scene = SyntheticScene::Room(3.0);
    scene.cylinders.push_back({Eigen::Vector2d(0.3, -0.2), 0.2, 1.7});
    scene.boxes.push_back({Eigen::Vector3d(-1.0, 0.5, 0.0), Eigen::Vector3d(-0.5, 1.0, 0.8)});
    for (size_t k = 0; k < calibration.kinects.size(); ++k) {
      depths.push_back(RenderDepth(scene, calibration.kinects[k], 8.0, 0.003, k + 1));
    }
  }
};

const Frame& TheFrame() {
  static const Frame frame;
  return frame;
}

void RunFrame(benchmark::State& state, const ReconstructOptions& options) {
  const Frame& frame = TheFrame();
  FrameReport total;
  size_t candidates = 0;
  for (auto _ : state) {
    FrameReport report;
    const auto found = ReconstructDepthFrame(frame.depths, frame.calibration, options, &report);
    candidates = found.size();
    total.fused_points = report.fused_points;
    total.points_after_planes = report.points_after_planes;
    total.clusters_found = report.clusters_found;
    total.back_projection_ms += report.back_projection_ms;
    total.normals_ms += report.normals_ms;
    total.fusion_ms += report.fusion_ms;
    total.plane_removal_ms += report.plane_removal_ms;
    total.clustering_ms += report.clustering_ms;
    benchmark::DoNotOptimize(found.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["back_projection_ms"] = total.back_projection_ms / n;
  state.counters["normals_ms"] = total.normals_ms / n;
  state.counters["fusion_ms"] = total.fusion_ms / n;
  state.counters["plane_removal_ms"] = total.plane_removal_ms / n;
  state.counters["clustering_ms"] = total.clustering_ms / n;
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["fused_points"] = static_cast<double>(total.fused_points);
  state.counters["points_after_planes"] = static_cast<double>(total.points_after_planes);
  state.counters["clusters"] = total.clusters_found;
}

void BM_ReconstructFrameDefaults(benchmark::State& state) { RunFrame(state, ReconstructOptions()); }
BENCHMARK(BM_ReconstructFrameDefaults)->Unit(benchmark::kMillisecond);

// The reference for edge_normals' cost: integral-image normals alone (edge points dropped).
void BM_ReconstructFrameWithoutEdgeNormals(benchmark::State& state) {
  ReconstructOptions options;
  options.edge_normals = false;
  RunFrame(state, options);
}
BENCHMARK(BM_ReconstructFrameWithoutEdgeNormals)->Unit(benchmark::kMillisecond);

void BM_ReconstructFrameCovarianceNormals(benchmark::State& state) {
  ReconstructOptions options;
  options.normal_method = NormalMethod::kIntegralCovariance;
  RunFrame(state, options);
}
BENCHMARK(BM_ReconstructFrameCovarianceNormals)->Unit(benchmark::kMillisecond);

void BM_ReconstructFrameFullResolution(benchmark::State& state) {
  ReconstructOptions options;
  options.pixel_stride = 1;
  options.normal_smoothing_px = 12;
  RunFrame(state, options);
}
BENCHMARK(BM_ReconstructFrameFullResolution)->Unit(benchmark::kMillisecond);

void BM_ReconstructFrameKnnNormals(benchmark::State& state) {
  ReconstructOptions options;
  options.normal_method = NormalMethod::kKnnPlaneFit;
  RunFrame(state, options);
}
BENCHMARK(BM_ReconstructFrameKnnNormals)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cylhon

CYLHON_BENCHMARK_MAIN()
