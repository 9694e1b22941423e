// One recorded three-Kinect frame to scored, oriented people (the goal, real time, is 33 ms per
// frame: three Kinect v1 at 30 Hz): back-projection, per-view normals, fusion (eq. 4), floor/wall
// removal, clusters, the descriptor with 4 hypotheses and the shipped RBF model's scores, with the
// wall time of each stage as counters. Beside it, in the same run, the reference: PCL's people
// detector on ONE Kinect of the same frame (BM_PCLPeople_OneView).
//
// The frames are a `scenes` frame (one or more people among 3-8 pieces of furniture) and a `crowd`
// frame (2-6 people, some side by side): the first frame of the first session of a recording
// named by $CYLHON_FRAME_BENCH_SCENES / $CYLHON_FRAME_BENCH_CROWD (e.g. a recording made by
// `make reproduce`), else of a one-scene recording simulated here from configs/datasets/<kind>.ini
// (kept in $TMPDIR for the next run). The calibration is the recording's calibration.yml when it
// has one, else its ground_truth.yml.
//
//   ninja -C build frame_bench && build/frame_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "bench/bench_main.h"
#include "baselines/pcl_people.h"
#include "classify/svm_model.h"
#include "core/config.h"
#include "core/parallel.h"
#include "core/version.h"
#include "cpc/reconstruct.h"
#include "detect/default_models.h"
#include "detect/detect.h"
#include "io/calibration_file.h"
#include "io/oni.h"
#include "io/recording.h"
#include "sim/simulate.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

// A one-scene recording of configs/datasets/<kind>.ini, simulated once per code version.
std::string SimulatedRecording(const std::string& kind) {
  const fs::path out =
      fs::temp_directory_path() / ("cylhon_frame_bench_" + kind + "_" + std::string(GitCommit()));
  if (fs::exists(out / "recording.ini")) return out.string();
  Config config =
      Config::Load(std::string(CYLHON_SOURCE_DIR) + "/configs/datasets/" + kind + ".ini");
  config.Set("dataset.human_captures=1");
  config.Set("dataset.object_captures=0");
  const std::string cache = DefaultAssetCache();
  if (!fs::exists(fs::path(cache) / ".fetch_assets.done")) config.Set("dataset.generated_assets=1");
  fs::remove_all(out);
  Simulate(ParseSimulateOptions(config), out.string(), 1, Shard(), "frame_bench " + kind, 2);
  return out.string();
}

struct BenchFrame {
  Calibration calibration;
  std::vector<DepthImage> depths;  // depths[k]: Kinect k+1's
  OniFrame kinect1;                // depth + registered RGB, for PCL's detector
  int people = 0;                  // labelled humans of the frame
};

BenchFrame LoadFrame(const std::string& kind, const char* environment_variable) {
  const char* given = std::getenv(environment_variable);
  const std::string recording = given && *given ? given : SimulatedRecording(kind);
  BenchFrame frame;
  const std::string calibration = fs::exists(recording + "/calibration.yml")
                                      ? recording + "/calibration.yml"
                                      : recording + "/ground_truth.yml";
  frame.calibration = ReadCalibration(calibration);
  std::vector<fs::path> sessions;
  for (const auto& entry : fs::directory_iterator(recording + "/sessions")) {
    if (entry.is_directory()) sessions.push_back(entry.path());
  }
  std::sort(sessions.begin(), sessions.end());
  if (sessions.empty()) throw Error(recording + ": no sessions");
  for (size_t k = 0; k < frame.calibration.kinects.size(); ++k) {
    OniStreamInfo info;
    std::vector<OniFrame> frames =
        ReadOni((sessions.front() / ("kinect" + std::to_string(k + 1) + ".oni")).string(), &info);
    DepthImage depth;
    depth.width = info.width;
    depth.height = info.height;
    depth.depth_mm = frames.front().depth_mm;
    frame.depths.push_back(std::move(depth));
    if (k == 0) frame.kinect1 = std::move(frames.front());
  }
  const std::string session = sessions.front().filename().string();
  for (const FrameLabel& label : ReadLabels(recording + "/labels.csv")) {
    if (label.session == session && label.frame == 0 && label.label_class == "human")
      ++frame.people;
  }
  return frame;
}

const BenchFrame& Scenes() {
  static const BenchFrame frame = LoadFrame("scenes", "CYLHON_FRAME_BENCH_SCENES");
  return frame;
}
const BenchFrame& Crowd() {
  static const BenchFrame frame = LoadFrame("crowd", "CYLHON_FRAME_BENCH_CROWD");
  return frame;
}

const SvmModel& ShippedModel() {
  static const SvmModel model = SvmModel::Load(FindDefaultModel(3));
  return model;
}

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// Depth images to detections, `threads` threads inside the frame; counters: each stage's wall ms.
void WholeFrame(benchmark::State& state, const BenchFrame& frame, DetectMethod method,
                int threads, const ReconstructOptions& reconstruct = ReconstructOptions()) {
  const DescriptorOptions descriptor;
  const ScanOptions scan;
  const SvmModel& model = ShippedModel();
  // As `cylhon detect` scores: batches through the support vectors as one matrix (SvmModel::Scores).
  const CylinderBatchScorer scorer = [&model](const float* rows, int count, int dimension,
                                              double* scores) {
    model.Scores(rows, count, dimension, scores);
  };
  FrameDetectReport total;
  size_t detections = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<OrganizedView> views(frame.depths.size());
    ParallelFor(views.size(), threads, [&](size_t k) {
      views[k] = BackProjectDepth(frame.depths[k], frame.calibration.kinects[k].intrinsics,
                                  reconstruct.min_depth_m, reconstruct.max_depth_m);
    });
    const double back_projection_ms = MsSince(start);
    FrameDetectReport report;
    const std::vector<Detection> found = DetectInFrame(
        views, frame.calibration, reconstruct, descriptor, scan, method, scorer, threads, &report);
    report.reconstruct.back_projection_ms += back_projection_ms;
    detections = found.size();
    total.Add(report);
    benchmark::DoNotOptimize(found.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["back_projection_ms"] = total.reconstruct.back_projection_ms / n;
  state.counters["normals_ms"] = total.reconstruct.normals_ms / n;
  state.counters["fusion_ms"] = total.reconstruct.fusion_ms / n;
  state.counters["plane_removal_ms"] = total.reconstruct.plane_removal_ms / n;
  state.counters["clustering_ms"] = total.reconstruct.clustering_ms / n;
  state.counters["describe_score_ms"] = total.describe_score_ms / n;
  state.counters["fused_points"] = double(total.reconstruct.fused_points) / n;
  state.counters["edge_normals"] = double(total.reconstruct.edge_normals) / n;
  state.counters["valid_points"] = double(total.reconstruct.valid_points) / n;
  state.counters["rows_scored"] = double(total.rows_scored) / n;
  state.counters["detections"] = double(detections);
  state.counters["candidates"] = double(total.candidates) / n;
  state.counters["people"] = frame.people;
}

void BM_WholeFrame_1thread(benchmark::State& state) {
  WholeFrame(state, Scenes(), DetectMethod::kClusters, 1);
}
void BM_WholeFrame_2threads(benchmark::State& state) {
  WholeFrame(state, Scenes(), DetectMethod::kClusters, 2);
}
void BM_WholeFrameCrowd_1thread(benchmark::State& state) {
  WholeFrame(state, Crowd(), DetectMethod::kClusters, 1);
}
void BM_WholeFrameCrowd_2threads(benchmark::State& state) {
  WholeFrame(state, Crowd(), DetectMethod::kClusters, 2);
}
// The same with configs/realtime.ini (RANSAC searched on at most 1000 points instead of 5000).
const ReconstructOptions& Realtime() {
  static const ReconstructOptions options = ReconstructOptionsBinding().Parse(
      Config::Load(std::string(CYLHON_SOURCE_DIR) + "/configs/realtime.ini"));
  return options;
}
void BM_WholeFrameRealtime_1thread(benchmark::State& state) {
  WholeFrame(state, Scenes(), DetectMethod::kClusters, 1, Realtime());
}
void BM_WholeFrameRealtime_2threads(benchmark::State& state) {
  WholeFrame(state, Scenes(), DetectMethod::kClusters, 2, Realtime());
}

// The dense scan (detect --method scan) on the same frames, the RBF model on every cylinder.
void BM_WholeFrameScan_2threads(benchmark::State& state) {
  WholeFrame(state, Scenes(), DetectMethod::kScan, 2);
}
void BM_WholeFrameScanCrowd_2threads(benchmark::State& state) {
  WholeFrame(state, Crowd(), DetectMethod::kScan, 2);
}

// The reference: PCL's people detector (Munaro et al.) on Kinect 1 of the same frame, from its
// depth + RGB to scored person clusters (cloud building included, as back-projection is above).
void PclPeopleOneView(benchmark::State& state, const BenchFrame& frame) {
  static const PclPeopleDetector detector;
  const KinectCalibration& kinect = frame.calibration.kinects.front();
  const Eigen::Vector4d ground = GroundPlaneInKinect(kinect.world_from_kinect);
  size_t found = 0;
  for (auto _ : state) {
    const OrganizedCloud cloud =
        CloudFromDepth(frame.kinect1.depth_mm, frame.kinect1.rgb, kinect.intrinsics);
    const std::vector<PersonDetection> people = detector.Detect(cloud, kinect.intrinsics, ground);
    found = people.size();
    benchmark::DoNotOptimize(people.data());
  }
  state.counters["person_clusters"] = double(found);
  state.counters["people"] = frame.people;
}
void BM_PCLPeople_OneView(benchmark::State& state) { PclPeopleOneView(state, Scenes()); }
void BM_PCLPeopleCrowd_OneView(benchmark::State& state) { PclPeopleOneView(state, Crowd()); }

// Wall time: with 2 threads the process's CPU time would count both.
BENCHMARK(BM_WholeFrame_1thread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeFrame_2threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PCLPeople_OneView)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeFrameRealtime_1thread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeFrameRealtime_2threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeFrameCrowd_1thread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeFrameCrowd_2threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PCLPeopleCrowd_OneView)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeFrameScan_2threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeFrameScanCrowd_2threads)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace cylhon

CYLHON_BENCHMARK_MAIN()
