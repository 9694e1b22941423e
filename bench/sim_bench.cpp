// Views rendered per second (Embree Kinect model, 640×480, all effects on) on a typical scene: the room
// and one person (a real asset when the cache is present, else a generated stand-in), three Kinects.
// The triangle count is reported as a counter.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "sim/kinect_renderer.h"
#include "sim/platform.h"
#include "sim/scene.h"

namespace cylhon {
namespace {

std::shared_ptr<AssetSource> Assets() {
  const std::string cache = DefaultAssetCache();
  return std::filesystem::exists(std::filesystem::path(cache) / ".fetch_assets.done")
             ? AssetSource::FromCache(cache)
             : AssetSource::Generated();
}

Scene TypicalScene(const AssetSource& assets, int clutter) {
  const auto people = assets.catalog().Select("human", "standing");
  const SceneOptions options;
  const Placement subject = Place(*people.front(), 0.1, -0.05, 30, 1, 1);
  std::vector<Placement> placed;
  if (clutter > 0) {
    placed = PlaceClutter(options, assets.catalog().Select("object"), clutter, 0.6, 3);
  }
  return ComposeScene(options, assets, subject, placed);
}

void BM_RenderView(benchmark::State& state) {
  const auto assets = Assets();
  const Scene scene = TypicalScene(*assets, static_cast<int>(state.range(0)));
  const KinectRenderer renderer(scene);
  const std::vector<KinectPose> kinects = PlatformKinects(PlatformOptions());
  const KinectOptions options;
  uint64_t seed = 0;
  for (auto _ : state) {
    const KinectView view = renderer.Render(kinects[0], {kinects[1], kinects[2]}, options, ++seed);
    benchmark::DoNotOptimize(view.depth_mm.data());
  }
  state.counters["triangles"] = static_cast<double>(renderer.triangle_count());
  state.counters["views_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderView)->Arg(0)->Arg(5)->Unit(benchmark::kMillisecond);

void BM_BuildScene(benchmark::State& state) {
  const auto assets = Assets();
  const Scene scene = TypicalScene(*assets, 5);
  for (auto _ : state) {
    const KinectRenderer renderer(scene);
    benchmark::DoNotOptimize(renderer.triangle_count());
  }
}
BENCHMARK(BM_BuildScene)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cylhon

BENCHMARK_MAIN();
