// Reconstruct(): every frame of a recording (DESIGN §4.3) through ReconstructFrame into a CandidateSet.
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>

#include "core/error.h"
#include "core/log.h"
#include "core/version.h"
#include "cpc/reconstruct.h"
#include "cpc/stages.h"
#include "io/oni.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

void RequireFile(const std::string& path, int kinect_count) {
  if (!fs::is_regular_file(path)) {
    throw Error(path + ": missing (the recording has kinect_count = " + std::to_string(kinect_count) +
                ", every Kinect needs its file)");
  }
}

// Runs one frame and appends its candidates (CPC then per-view clouds) to `set`.
struct FrameSink {
  const Calibration& calibration;
  const ReconstructOptions& options;
  const std::map<std::string, std::vector<FrameLabel>>& labels_by_sample;
  CandidateSet* set;
  int frames = 0;
  int labelled_frames = 0;
  int labelled_frames_with_one_match = 0;
  FrameReport totals;

  void Add(const std::string& sample_id, std::vector<FrameCandidate> candidates,
           const FrameReport& report) {
    const auto found = labels_by_sample.find(sample_id);
    static const std::vector<FrameLabel> kNoLabels;
    const std::vector<FrameLabel>& labels = found == labels_by_sample.end() ? kNoLabels : found->second;
    MatchLabels(&candidates, labels, sample_id, options);
    ++frames;
    // A frame's labels are its subject and, in cluttered scenes, the clutter objects: each should
    // come out as one candidate (MatchLabels gives a label to at most one).
    int expected = 0;
    for (const auto& label : labels) expected += label.label_class == "human" || label.label_class == "object";
    int matched = 0;
    for (const auto& candidate : candidates) matched += candidate.cpc.label >= 0 ? 1 : 0;
    if (expected > 0) {
      ++labelled_frames;
      if (matched == expected) {
        ++labelled_frames_with_one_match;
      } else {
        spdlog::warn("{}: {} of its {} labels matched to a candidate, {} candidates in all", sample_id,
                     matched, expected, candidates.size());
      }
    }
    spdlog::debug("{}: {} candidates, {} planes, {:.1f} ms", sample_id, candidates.size(),
                  report.planes_removed, report.TotalMs());
    totals.Add(report);
    for (auto& candidate : candidates) {
      set->candidates.push_back(std::move(candidate.cpc));
      for (auto& view : candidate.views) set->candidates.push_back(std::move(view));
    }
  }
};

std::string FrameSampleId(const std::string& session, int frame) {
  FrameLabel label;
  label.session = session;
  label.frame = frame;
  return label.SampleId();
}

}  // namespace

void ForEachRecordingFrame(const std::string& recording_dir, const Calibration& calibration,
                           const ReconstructOptions& options, const Shard& shard,
                           const std::string& calibration_name, const RecordingFrameSink& sink) {
  const RecordingInfo info = ReadRecordingInfo(recording_dir);
  CheckKinectCount(calibration, info.kinect_count, calibration_name);
  if (!info.has_oni && !info.has_pcd) {
    throw Error(RecordingIniPath(recording_dir) + ": neither has_oni nor has_pcd is true");
  }
  const int kinects = info.kinect_count;
  size_t frame_number = 0;  // across sessions, for the shard
  for (const std::string& session : info.sessions) {
    if (info.has_oni) {
      std::vector<std::vector<OniFrame>> frames(kinects);
      for (int k = 0; k < kinects; ++k) {
        const std::string path = SessionOniPath(recording_dir, session, k + 1);
        RequireFile(path, kinects);
        OniStreamInfo stream;
        frames[k] = ReadOni(path, &stream);
        const Intrinsics& intrinsics = calibration.kinects[k].intrinsics;
        if (stream.width != intrinsics.width || stream.height != intrinsics.height) {
          throw Error(path + ": depth stream is " + std::to_string(stream.width) + "x" +
                      std::to_string(stream.height) + " but " + calibration_name + " says " +
                      std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height));
        }
        if (frames[k].size() != frames[0].size()) {
          throw Error(path + ": " + std::to_string(frames[k].size()) + " frames but kinect1.oni has " +
                      std::to_string(frames[0].size()));
        }
      }
      for (size_t f = 0; f < frames[0].size(); ++f, ++frame_number) {
        if (!shard.Owns(frame_number)) continue;
        const std::clock_t start = std::clock();
        std::vector<OrganizedView> views;
        views.reserve(kinects);
        for (int k = 0; k < kinects; ++k) {
          DepthImage depth;
          depth.width = calibration.kinects[k].intrinsics.width;
          depth.height = calibration.kinects[k].intrinsics.height;
          depth.depth_mm = std::move(frames[k][f].depth_mm);
          frames[k][f].rgb.clear();
          views.push_back(BackProjectDepth(depth, calibration.kinects[k].intrinsics,
                                           options.min_depth_m, options.max_depth_m));
        }
        const double back_projection_ms =
            1000.0 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
        sink(session, static_cast<int>(f), &views, back_projection_ms);
      }
    } else {
      int frame_count = 0;
      while (fs::is_regular_file(SessionPcdPath(recording_dir, session, 1, frame_count))) ++frame_count;
      if (frame_count == 0) RequireFile(SessionPcdPath(recording_dir, session, 1, 0), kinects);
      for (int f = 0; f < frame_count; ++f, ++frame_number) {
        if (!shard.Owns(frame_number)) continue;
        std::vector<OrganizedView> views;
        for (int k = 0; k < kinects; ++k) {
          const std::string path = SessionPcdPath(recording_dir, session, k + 1, f);
          RequireFile(path, kinects);
          views.push_back(ReadPcdView(path));
          const Intrinsics& intrinsics = calibration.kinects[k].intrinsics;
          if (views.back().width != intrinsics.width || views.back().height != intrinsics.height) {
            throw Error(path + ": cloud is " + std::to_string(views.back().width) + "x" +
                        std::to_string(views.back().height) + " but " + calibration_name + " says " +
                        std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height));
          }
          for (auto& point : views.back().points_in_camera) {  // same depth range as the ONI path
            if (!(point.z() >= options.min_depth_m && point.z() <= options.max_depth_m)) {
              point.setConstant(std::numeric_limits<float>::quiet_NaN());
            }
          }
        }
        sink(session, f, &views, 0.0);
      }
    }
  }
}

CandidateSet Reconstruct(const std::string& recording_dir, const Calibration& calibration,
                         const ReconstructOptions& options, const Shard& shard,
                         const std::string& calibration_name) {
  const RecordingInfo info = ReadRecordingInfo(recording_dir);
  CheckKinectCount(calibration, info.kinect_count, calibration_name);
  if (!info.has_oni && !info.has_pcd) {
    throw Error(RecordingIniPath(recording_dir) + ": neither has_oni nor has_pcd is true");
  }
  // labels.csv is optional: a user's own recording has none (`cylhon import`).
  std::map<std::string, std::vector<FrameLabel>> labels_by_sample;
  const std::string labels_path = recording_dir + "/labels.csv";
  if (fs::is_regular_file(labels_path)) {
    for (const FrameLabel& label : ReadLabels(labels_path)) {
      labels_by_sample[label.SampleId()].push_back(label);
    }
  } else {
    spdlog::warn("{}: no labels; every candidate is a background remnant (label -1)", labels_path);
  }

  CandidateSet set;
  FrameSink sink{calibration, options, labels_by_sample, &set, 0, 0, 0, FrameReport()};
  ForEachRecordingFrame(recording_dir, calibration, options, shard, calibration_name,
                        [&](const std::string& session, int frame,
                            std::vector<OrganizedView>* views, double back_projection_ms) {
                          FrameReport report;
                          auto candidates = ReconstructFrame(*views, calibration, options, &report);
                          report.back_projection_ms += back_projection_ms;
                          sink.Add(FrameSampleId(session, frame), std::move(candidates), report);
                        });
  spdlog::info(
      "reconstruct: {} frames (shard {}), {} candidate clouds; {} of {} labelled frames with one "
      "matched candidate per label; stage totals (ms): back-projection {:.0f}, normals {:.0f}, fusion "
      "{:.0f}, planes {:.0f}, clusters {:.0f}; of {} points read, {} got an edge normal, {} were "
      "dropped (no normal)",
      sink.frames, shard.ToString(), set.candidates.size(), sink.labelled_frames_with_one_match,
      sink.labelled_frames, sink.totals.back_projection_ms, sink.totals.normals_ms,
      sink.totals.fusion_ms, sink.totals.plane_removal_ms, sink.totals.clustering_ms,
      sink.totals.valid_points, sink.totals.edge_normals, sink.totals.degenerate_normals);
  set.attributes["reconstruct_options"] = ReconstructOptionsBinding().Format(options);
  set.attributes["source_recording"] = recording_dir;
  set.attributes["calibration_file"] = calibration_name;
  set.attributes["git_commit"] = GitCommit();
  set.attributes["shard"] = shard.ToString();
  return set;
}

}  // namespace cylhon
