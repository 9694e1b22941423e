// The per-Kinect part of a frame (stages.h, KinectClouds) as one list of tasks for the threads.
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "cpc/stages.h"

namespace cylhon {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Which of a frame's tasks have ended, for the tasks that wait on them. The waits spin (yielding):
// they last a few milliseconds at most, and with a condition variable instead the two-thread
// frame_bench frame took 45 ms instead of 26-28 on this VM (a woken thread starts late). When a
// task throws, the waiting ones return at once (ParallelFor rethrows the error and starts no
// further task).
class TaskBoard {
 public:
  explicit TaskBoard(size_t views) : normals_done_(views), bands_left_(views) {}
  void SetBands(size_t view, int bands) { bands_left_[view] = bands; }
  void NormalsDone(size_t view) { normals_done_[view] = true; }
  void BandDone(size_t view) { --bands_left_[view]; }
  void Abort() { aborted_ = true; }
  // False when a task failed.
  bool WaitForNormals(size_t view) {
    return Wait([&] { return normals_done_[view].load(); });
  }
  bool WaitForBands(size_t view) {
    return Wait([&] { return bands_left_[view].load() == 0; });
  }

 private:
  template <typename Condition>
  bool Wait(Condition condition) {
    while (!aborted_ && !condition()) std::this_thread::yield();
    return !aborted_;
  }
  std::vector<std::atomic<bool>> normals_done_;
  std::vector<std::atomic<int>> bands_left_;
  std::atomic<bool> aborted_{false};
};

}  // namespace

std::vector<KinectCloud> KinectClouds(const std::vector<OrganizedView>& views,
                                      const Calibration& calibration,
                                      const ReconstructOptions& options, int threads) {
  CYLHON_CHECK(views.size() == calibration.kinects.size());
  const size_t count = views.size();
  const bool integral = options.normal_method != NormalMethod::kKnnPlaneFit;
  // With integral images, each view's per-pixel rest (the edge fallback, most of its time) in bands
  // of rows, several per thread so that the threads end together.
  const int bands = integral ? (threads > 1 ? 8 * threads : 1) : 0;
  struct Work {
    OrganizedView strided;
    std::vector<Eigen::Vector3f> integral_normals;
    std::vector<OrientedCloud> band_clouds;
    std::vector<size_t> band_degenerate, band_edge;
    std::vector<double> band_ms;
  };
  std::vector<Work> work(count);
  std::vector<KinectCloud> out(count);
  TaskBoard board(count);
  for (size_t k = 0; k < count; ++k) {
    board.SetBands(k, bands);
    work[k].band_clouds.resize(bands);
    work[k].band_degenerate.assign(bands, 0);
    work[k].band_edge.assign(bands, 0);
    work[k].band_ms.assign(bands, 0);
  }
  // Tasks in the order they are taken: every view's normals, every view's bands, every view's
  // fusion. A task waits only on earlier ones, which a thread has already taken, so none waits
  // forever; the tasks' results are joined in Kinect and row order whatever thread ran them.
  const size_t band_tasks = count * static_cast<size_t>(bands);
  const size_t tasks = count + band_tasks + count;
  ParallelFor(tasks, threads, [&](size_t task) {
    try {
      if (task < count) {  // the view's integral-image normals (or all of its kNN normals)
        const size_t k = task;
        const auto start = Clock::now();
        work[k].strided = Subsample(views[k], options.pixel_stride);
        size_t valid = 0;  // counted here: neighbouring views' counters share cache lines
        for (const auto& point : work[k].strided.points_in_camera)
          valid += std::isfinite(point.z()) ? 1 : 0;
        out[k].valid = valid;
        if (integral) {
          work[k].integral_normals = IntegralImageNormals(work[k].strided, options);
        } else {
          out[k].cloud = EstimateViewNormals(work[k].strided, static_cast<int>(k), options,
                                             &out[k].degenerate, &out[k].edge);
        }
        out[k].normals_ms = MsSince(start);
        board.NormalsDone(k);
      } else if (task < count + band_tasks) {  // one band of the view's rows
        const size_t k = (task - count) / bands;
        const int band = static_cast<int>((task - count) % bands);
        if (!board.WaitForNormals(k)) return;
        const auto start = Clock::now();
        Work& view = work[k];
        const int height = view.strided.height;
        view.band_clouds[band] =
            FinishViewNormals(view.strided, view.integral_normals, static_cast<int>(k), options,
                              height * band / bands, height * (band + 1) / bands,
                              &view.band_degenerate[band], &view.band_edge[band]);
        view.band_ms[band] = MsSince(start);
        board.BandDone(k);
      } else {  // the view's cloud: its bands joined, eq. 4, the voxel grid
        const size_t k = task - count - band_tasks;
        if (!board.WaitForNormals(k) || !board.WaitForBands(k)) return;
        auto start = Clock::now();
        Work& view = work[k];
        KinectCloud& result = out[k];
        for (int band = 0; band < bands; ++band) {
          if (band == 0) {
            result.cloud = std::move(view.band_clouds[0]);
          } else {
            result.cloud.Append(view.band_clouds[band]);
          }
          result.degenerate += view.band_degenerate[band];
          result.edge += view.band_edge[band];
          result.normals_ms += view.band_ms[band];
        }
        view = Work();
        result.normals_ms += MsSince(start);
        start = Clock::now();
        TransformCloud(calibration.kinects[k].world_from_kinect, &result.cloud);
        result.cloud = VoxelDownsample(result.cloud, options.voxel_size_m);
        result.fusion_ms = MsSince(start);
      }
    } catch (...) {
      board.Abort();
      throw;
    }
  });
  return out;
}

}  // namespace cylhon
