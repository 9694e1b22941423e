// RBF SVM scoring (the real-time frame's score stage): libsvm's sparse svm_predict_probability row
// by row against the dense path (SvmModel::Scores: the support vectors as one matrix, the rows one
// matrix product), for the 4 hypotheses of one candidate and for 64 rows (a frame's cells), with
// the shipped complete-cloud detector (models/cpc.svm.xz: 679 support vectors × 2560 values, found
// as `cylhon detect` finds it). Rows: CylHON descriptors of a human-like cloud at 64 hypotheses.
// BM_SvmMatrix's speedup_vs_libsvm counter times both paths on the same rows in the same run.
//
//   ninja -C build svm_bench && build/svm_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "bench/bench_main.h"
#include "classify/svm_model.h"
#include "core/rng.h"
#include "descriptor/descriptor.h"
#include "detect/default_models.h"

namespace cylhon {
namespace {

struct Setup {
  SvmModel model;
  int dimension = 0;
  std::vector<float> rows;  // 64 rows
  Setup() {
    model = SvmModel::Load(FindDefaultModel(3));
    // A person-sized cloud: points on a vertical elliptic cylinder and a sphere, noisy normals.
    Rng rng(SeedFor(1, "svm_bench"));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<Eigen::Vector3f> points, normals;
    for (int i = 0; i < 20000; ++i) {
      const double angle = 2 * M_PI * unit(rng);
      Eigen::Vector3d normal(std::cos(angle) / 0.15, std::sin(angle) / 0.25, 0);
      Eigen::Vector3d point(0.15 * std::cos(angle), 0.25 * std::sin(angle), 1.5 * unit(rng));
      if (i % 5 == 0) {
        normal = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
        point = Eigen::Vector3d(0, 0, 1.6) + 0.1 * normal.normalized();
      }
      normal = (normal.normalized() + 0.1 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)))
                   .normalized();
      points.push_back(point.cast<float>());
      normals.push_back(normal.cast<float>());
    }
    DescriptorOptions options;  // Table 1, as the shipped model
    options.hypotheses = 64;
    const CylHon describer(options);
    dimension = describer.dimension();
    rows.resize(size_t(options.hypotheses) * dimension);
    describer.DescribeAll(describer.Prepare(points, normals), HypothesisAngles(options),
                          rows.data());
  }
};

const Setup& TheSetup() {
  static const Setup setup;
  return setup;
}

void LibsvmScores(const Setup& setup, int count, double* out) {
  for (int r = 0; r < count; ++r) {
    out[r] = setup.model.LibsvmHumanProbability(setup.rows.data() + size_t(r) * setup.dimension,
                                                setup.dimension);
  }
}

void BM_SvmLibsvm(benchmark::State& state) {
  const Setup& setup = TheSetup();
  const int count = static_cast<int>(state.range(0));
  std::vector<double> scores(count);
  for (auto _ : state) {
    LibsvmScores(setup, count, scores.data());
    benchmark::DoNotOptimize(scores.data());
  }
  state.counters["support_vectors"] = setup.model.support_vectors();
  state.counters["rows/s"] =
      benchmark::Counter(count, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SvmMatrix(benchmark::State& state) {
  const Setup& setup = TheSetup();
  const int count = static_cast<int>(state.range(0));
  std::vector<double> scores(count), reference(count);
  for (auto _ : state) {
    setup.model.Scores(setup.rows.data(), count, setup.dimension, scores.data());
    benchmark::DoNotOptimize(scores.data());
  }
  state.counters["support_vectors"] = setup.model.support_vectors();
  state.counters["rows/s"] =
      benchmark::Counter(count, benchmark::Counter::kIsIterationInvariantRate);
  // Both paths again on the same rows, alternating, best of 5 each: the ratio of this run.
  using Clock = std::chrono::steady_clock;
  double best_libsvm = INFINITY, best_matrix = INFINITY, difference = 0;
  for (int repeat = 0; repeat < 5; ++repeat) {
    Clock::time_point start = Clock::now();
    LibsvmScores(setup, count, reference.data());
    best_libsvm =
        std::min(best_libsvm, std::chrono::duration<double>(Clock::now() - start).count());
    start = Clock::now();
    setup.model.Scores(setup.rows.data(), count, setup.dimension, scores.data());
    best_matrix =
        std::min(best_matrix, std::chrono::duration<double>(Clock::now() - start).count());
  }
  for (int r = 0; r < count; ++r)
    difference = std::max(difference, std::abs(scores[r] - reference[r]));
  state.counters["speedup_vs_libsvm"] = best_libsvm / best_matrix;
  state.counters["max_abs_P_diff"] = difference;
}

BENCHMARK(BM_SvmLibsvm)->Arg(4)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SvmMatrix)->Arg(4)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cylhon

CYLHON_BENCHMARK_MAIN()
