// `cylhon detect`: the people in every frame of a recording — labels.csv is not needed — by the
// dense scan (detect/scan.h) or by today's candidates (the clusters of cpc/reconstruct.h, each
// described at its centroid), scored by a model (a CylinderScorer, e.g. an SVM's Score).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/run_options.h"
#include "cpc/reconstruct.h"
#include "descriptor/descriptor.h"
#include "detect/scan.h"

namespace cylhon {

/// \brief How the people are found.
enum class DetectMethod {
  kScan,      // the dense cylinder scan + non-maximum suppression (paper §4)
  kClusters,  // one cylinder per Euclidean cluster (the candidates of `cylhon reconstruct`)
};
/// \brief "scan" or "clusters"; throws UsageError naming the accepted names otherwise.
DetectMethod ParseDetectMethod(const std::string& name);
std::string DetectMethodName(DetectMethod method);

/// \brief One person found: the CSV row of detections.csv.
struct DetectionRow {
  std::string session;
  int frame = 0;
  Detection detection;
  DetectMethod method = DetectMethod::kScan;
};

/// \brief What a run did.
struct DetectStats {
  int frames = 0;
  size_t scored_cells = 0;         // scan: cells described and scored, all frames
  size_t candidates = 0;           // clusters: CPC candidates scored, all frames
  double seconds_reconstruct = 0;  // CPU time: views -> cloud after floor/wall removal
  double seconds_score = 0;        // CPU time: describing and scoring
};

/// \brief One frame as DetectInRecording saw it (e.g. for a preview; valid during the call only).
struct DetectedFrame {
  const std::string& session;
  int frame;
  const std::vector<OrganizedView>& views;  // views[k]: Kinect k+1's, camera frame, full size
  const OrientedCloud& remaining;           // world frame, after floor/wall removal
  const std::vector<Detection>& detections;
};
using DetectedFrameSink = std::function<void(const DetectedFrame& frame)>;

/// \brief The people in every frame of the recording the shard owns (frames numbered across
/// sessions). Clusters: a candidate scoring at least scan.min_score is a detection at its centroid
/// (candidates with fewer than descriptor.min_points points inside the cylinder are not scored).
/// `on_frame`, when given, is called once per frame after its detections are found.
/// Throws cylhon::Error as ForEachRecordingFrame does.
std::vector<DetectionRow> DetectInRecording(
    const std::string& recording_dir, const Calibration& calibration,
    const std::string& calibration_name, const ReconstructOptions& reconstruct,
    const DescriptorOptions& descriptor, const ScanOptions& scan, DetectMethod method,
    const CylinderScorer& scorer, const Shard& shard = Shard(), DetectStats* stats = nullptr,
    const DetectedFrameSink& on_frame = nullptr);

/// \brief detections.csv: the header `session,frame,x_m,y_m,score,facing_deg,method` and one row
/// per detection (fixed decimals, so the same detections give the same bytes).
std::string FormatDetectionsCsv(const std::vector<DetectionRow>& rows);

}  // namespace cylhon
