// Building one posed, dressed MakeHuman person (goal: <= 10 ms on one core) beside
// rendering one Kinect view of it in the same run, the reference. Three costs: a new subject (morph
// targets, joints, garment and hair fitting, pose, skinning), a new pose of a known subject (the
// frames of a session: the rest body is cached), and the 640x480 view with every Kinect effect on.
#include <benchmark/benchmark.h>

#include "bench/bench_main.h"
#include "sim/kinect_renderer.h"
#include "sim/people.h"
#include "sim/platform.h"
#include "sim/scene.h"

namespace cylhon {
namespace {

const People& TheModel() {
  static const auto people = People::Load("");
  return *people;
}

body::PoseSpec Walking(double phase) {
  body::PoseSpec pose = body::PoseSpec::Draw(body::PoseFamily::kWalking, 7);
  pose.phase = phase;
  return pose;
}

// A new subject every iteration (the data files are read once, before timing).
void BM_BuildNewSubject(benchmark::State& state) {
  const People& people = TheModel();
  people.Build(People::Subject("bench", 0), Walking(0));  // loads every file the draws can need
  for (int i = 1; i < 40; ++i) people.Build(People::Subject("bench", i), Walking(0));
  int index = 1000;
  size_t triangles = 0;
  for (auto _ : state) {
    const PersonMeshes person = people.Build(People::Subject("bench", index++), Walking(0.3));
    triangles = person.meshes.front().triangles.size();
    benchmark::DoNotOptimize(person.meshes.front().vertices.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_BuildNewSubject)->Unit(benchmark::kMillisecond);

// The next frame of a session: same subject, the gait advanced.
void BM_BuildNextFrame(benchmark::State& state) {
  const People& people = TheModel();
  const body::Subject subject = People::Subject("bench", 1);
  double phase = 0;
  for (auto _ : state) {
    const PersonMeshes person = people.Build(subject, Walking(phase));
    phase = std::fmod(phase + 0.15, 1.0);
    benchmark::DoNotOptimize(person.meshes.front().vertices.data());
  }
}
BENCHMARK(BM_BuildNextFrame)->Unit(benchmark::kMillisecond);

// The reference: one 640x480 view of the room and that person.
void BM_RenderViewOfPerson(benchmark::State& state) {
  const People& people = TheModel();
  const body::Subject subject = People::Subject("bench", 1);
  const std::vector<Mesh> meshes = people.Build(subject, Walking(0.3)).meshes;
  Placement placement;
  placement.asset_id = subject.id;
  placement.yaw_deg = 30;
  const auto assets = AssetSource::Generated();
  const Scene scene = ComposeScene(SceneOptions(), *assets, placement, {}, nullptr, &meshes);
  const KinectRenderer renderer(scene);
  const std::vector<KinectPose> kinects = PlatformKinects(PlatformOptions());
  uint64_t seed = 0;
  for (auto _ : state) {
    const KinectView view =
        renderer.Render(kinects[0], {kinects[1], kinects[2]}, KinectOptions(), ++seed);
    benchmark::DoNotOptimize(view.depth_mm.data());
  }
  state.counters["triangles"] = static_cast<double>(renderer.triangle_count());
}
BENCHMARK(BM_RenderViewOfPerson)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cylhon

CYLHON_BENCHMARK_MAIN()
