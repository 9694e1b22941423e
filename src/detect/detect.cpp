#include "detect/detect.h"

#include <time.h>

#include <cstdio>
#include <ctime>

#include "core/error.h"
#include "core/log.h"
#include "core/parallel.h"

namespace cylhon {
namespace {

// CPU time of the calling thread (std::clock() would add the other threads' work).
double ThreadCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return double(now.tv_sec) + 1e-9 * double(now.tv_nsec);
}

}  // namespace

DetectMethod ParseDetectMethod(const std::string& name) {
  if (name == "scan") return DetectMethod::kScan;
  if (name == "clusters") return DetectMethod::kClusters;
  if (name == "pcl-people") return DetectMethod::kPclPeople;
  throw UsageError("cylhon detect: --method '" + name +
                   "' is not one of scan, clusters, pcl-people");
}

std::string DetectMethodName(DetectMethod method) {
  switch (method) {
    case DetectMethod::kScan:
      return "scan";
    case DetectMethod::kClusters:
      return "clusters";
    case DetectMethod::kPclPeople:
      return "pcl-people";
  }
  return "?";
}

bool DetectMethodNeedsModel(DetectMethod method) { return method != DetectMethod::kPclPeople; }

namespace {

// One frame's detections and what finding them cost (CPU time of the thread that did it).
struct FrameResult {
  std::vector<Detection> found;
  DetectStats stats;
  OrientedCloud remaining;  // after floor/wall removal, kept for on_frame
};

FrameResult DetectFrame(const std::string& session, int frame,
                        const std::vector<OrganizedView>& views, const Calibration& calibration,
                        const ReconstructOptions& reconstruct, const DescriptorOptions& descriptor,
                        const ScanOptions& scan, DetectMethod method,
                        const CylinderBatchScorer& scorer) {
  FrameResult result;
  result.stats.frames = 1;
  double start = ThreadCpuSeconds();
  OrientedCloud& remaining = result.remaining;
  const std::vector<FrameCandidate> candidates =
      ReconstructFrame(views, calibration, reconstruct, nullptr, &remaining);
  result.stats.seconds_reconstruct = ThreadCpuSeconds() - start;
  start = ThreadCpuSeconds();
  if (method == DetectMethod::kScan) {
    ScanStats scan_stats;
    result.found =
        ScanCloud(remaining.points, remaining.normals, descriptor, scan, scorer, &scan_stats);
    result.stats.scored_cells = scan_stats.scored_cells;
    spdlog::debug(
        "{}/{}: {} points after floor/walls, {} of {} grid cells scored, {} points "
        "gathered, {} detections",
        session, frame, scan_stats.points, scan_stats.scored_cells, scan_stats.grid_cells,
        scan_stats.points_gathered, result.found.size());
  } else {
    const CylHon describer(descriptor);
    const std::vector<double> hypotheses = HypothesisAngles(descriptor);
    const int dimension = describer.dimension();
    const size_t rows_per_candidate = hypotheses.size();
    // Every hypothesis of every candidate of the frame described first (one pass each), then
    // scored as one batch (an RBF model's matrix product reads its support vectors once).
    std::vector<Detection> described;
    std::vector<float> rows;
    PreparedCloud prepared;
    for (const FrameCandidate& candidate : candidates) {
      describer.Prepare(candidate.cpc.points_in_world, candidate.cpc.normals_in_world, &prepared);
      if (prepared.points_inside < descriptor.min_points) continue;
      ++result.stats.candidates;
      Detection detection;
      detection.x_m = prepared.axis_xy.x();
      detection.y_m = prepared.axis_xy.y();
      detection.points = prepared.points_inside;
      detection.score = -INFINITY;
      described.push_back(detection);
      rows.resize(described.size() * rows_per_candidate * dimension);
      describer.DescribeAll(prepared, hypotheses,
                            rows.data() + (described.size() - 1) * rows_per_candidate * dimension);
    }
    std::vector<double> scores(described.size() * rows_per_candidate);
    if (!described.empty())
      scorer(rows.data(), static_cast<int>(scores.size()), dimension, scores.data());
    for (size_t c = 0; c < described.size(); ++c) {
      Detection& detection = described[c];
      for (size_t k = 0; k < rows_per_candidate; ++k) {
        if (scores[c * rows_per_candidate + k] > detection.score) {
          detection.score = scores[c * rows_per_candidate + k];
          detection.facing_deg = hypotheses[k];
        }
      }
      if (detection.score >= scan.min_score) result.found.push_back(detection);
    }
  }
  result.stats.seconds_score = ThreadCpuSeconds() - start;
  return result;
}

}  // namespace

std::vector<DetectionRow> DetectInRecording(
    const std::string& recording_dir, const Calibration& calibration,
    const std::string& calibration_name, const ReconstructOptions& reconstruct,
    const DescriptorOptions& descriptor, const ScanOptions& scan, DetectMethod method,
    const CylinderScorer& scorer, const Shard& shard, DetectStats* stats,
    const DetectedFrameSink& on_frame, int threads) {
  return DetectInRecording(recording_dir, calibration, calibration_name, reconstruct, descriptor,
                           scan, method, RowByRow(scorer), shard, stats, on_frame, threads);
}

std::vector<DetectionRow> DetectInRecording(
    const std::string& recording_dir, const Calibration& calibration,
    const std::string& calibration_name, const ReconstructOptions& reconstruct,
    const DescriptorOptions& descriptor, const ScanOptions& scan, DetectMethod method,
    const CylinderBatchScorer& scorer, const Shard& shard, DetectStats* stats,
    const DetectedFrameSink& on_frame, int threads) {
  if (method == DetectMethod::kPclPeople) {
    return MergeKinects(DetectPclPeopleEachKinect(recording_dir, calibration, calibration_name,
                                                  scan.pcl_min_confidence, shard, stats),
                        scan.nms_radius_m);
  }
  CYLHON_CHECK(scorer);
  CYLHON_CHECK(threads >= 1);
  DetectStats local;
  std::vector<DetectionRow> rows;
  // Frames are read in order and detected in batches of 2 × threads (each frame's views held
  // until its batch is done); results are appended in frame order, so they do not depend on the
  // thread count.
  struct Pending {
    std::string session;
    int frame = 0;
    std::vector<OrganizedView> views;
  };
  std::vector<Pending> batch;
  const auto flush = [&] {
    std::vector<FrameResult> results(batch.size());
    ParallelFor(batch.size(), threads, [&](size_t i) {
      results[i] = DetectFrame(batch[i].session, batch[i].frame, batch[i].views, calibration,
                               reconstruct, descriptor, scan, method, scorer);
    });
    for (size_t i = 0; i < batch.size(); ++i) {
      const DetectStats& frame = results[i].stats;
      local.frames += frame.frames;
      local.scored_cells += frame.scored_cells;
      local.candidates += frame.candidates;
      local.seconds_reconstruct += frame.seconds_reconstruct;
      local.seconds_score += frame.seconds_score;
      if (on_frame) {
        on_frame({batch[i].session, batch[i].frame, batch[i].views, results[i].remaining,
                  results[i].found});
      }
      for (const Detection& detection : results[i].found)
        rows.push_back({batch[i].session, batch[i].frame, detection, method});
    }
    batch.clear();
  };
  ForEachRecordingFrame(
      recording_dir, calibration, reconstruct, shard, calibration_name,
      [&](const std::string& session, int frame, std::vector<OrganizedView>* views, double) {
        batch.push_back({session, frame, std::move(*views)});
        if (batch.size() >= size_t(2 * threads)) flush();
      });
  flush();
  if (stats != nullptr) *stats = local;
  return rows;
}

std::string FormatDetectionsCsv(const std::vector<DetectionRow>& rows) {
  std::string text = "session,frame,x_m,y_m,score,facing_deg,method\n";
  char line[256];
  for (const DetectionRow& row : rows) {
    std::snprintf(line, sizeof(line), "%s,%d,%.3f,%.3f,%.4f,%.1f,%s\n", row.session.c_str(),
                  row.frame, row.detection.x_m, row.detection.y_m, row.detection.score,
                  row.detection.facing_deg, DetectMethodName(row.method).c_str());
    text += line;
  }
  return text;
}

}  // namespace cylhon
