#include "detect/detect.h"

#include <cstdio>
#include <ctime>

#include "core/error.h"
#include "core/log.h"

namespace cylhon {
namespace {

double SecondsSince(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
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

std::vector<DetectionRow> DetectInRecording(
    const std::string& recording_dir, const Calibration& calibration,
    const std::string& calibration_name, const ReconstructOptions& reconstruct,
    const DescriptorOptions& descriptor, const ScanOptions& scan, DetectMethod method,
    const CylinderScorer& scorer, const Shard& shard, DetectStats* stats) {
  if (method == DetectMethod::kPclPeople) {
    return MergeKinects(DetectPclPeopleEachKinect(recording_dir, calibration, calibration_name,
                                                  scan.pcl_min_confidence, shard, stats),
                        scan.nms_radius_m);
  }
  CYLHON_CHECK(scorer);
  DetectStats local;
  std::vector<DetectionRow> rows;
  const CylHon describer(descriptor);
  const std::vector<double> hypotheses = HypothesisAngles(descriptor);
  std::vector<float> row(describer.dimension());
  ForEachRecordingFrame(
      recording_dir, calibration, reconstruct, shard, calibration_name,
      [&](const std::string& session, int frame, std::vector<OrganizedView>* views, double) {
        ++local.frames;
        std::clock_t start = std::clock();
        OrientedCloud remaining;
        const std::vector<FrameCandidate> candidates =
            ReconstructFrame(*views, calibration, reconstruct, nullptr, &remaining);
        local.seconds_reconstruct += SecondsSince(start);
        start = std::clock();
        std::vector<Detection> found;
        if (method == DetectMethod::kScan) {
          ScanStats scan_stats;
          found =
              ScanCloud(remaining.points, remaining.normals, descriptor, scan, scorer, &scan_stats);
          local.scored_cells += scan_stats.scored_cells;
          spdlog::debug(
              "{}/{}: {} points after floor/walls, {} of {} grid cells scored, {} points "
              "gathered, {} detections",
              session, frame, scan_stats.points, scan_stats.scored_cells, scan_stats.grid_cells,
              scan_stats.points_gathered, found.size());
        } else {
          for (const FrameCandidate& candidate : candidates) {
            const PreparedCloud prepared =
                describer.Prepare(candidate.cpc.points_in_world, candidate.cpc.normals_in_world);
            if (prepared.points_inside < descriptor.min_points) continue;
            ++local.candidates;
            Detection detection;
            detection.x_m = prepared.axis_xy.x();
            detection.y_m = prepared.axis_xy.y();
            detection.points = prepared.points_inside;
            detection.score = -INFINITY;
            for (double hypothesis_deg : hypotheses) {
              describer.Describe(prepared, hypothesis_deg, row.data());
              const double score = scorer(row.data(), describer.dimension());
              if (score > detection.score) {
                detection.score = score;
                detection.facing_deg = hypothesis_deg;
              }
            }
            if (detection.score >= scan.min_score) found.push_back(detection);
          }
        }
        local.seconds_score += SecondsSince(start);
        for (const Detection& detection : found)
          rows.push_back({session, frame, detection, method});
      });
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
