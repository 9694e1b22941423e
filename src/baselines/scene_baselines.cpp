#include "baselines/scene_baselines.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "io/oni.h"
#include "io/recording.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

std::string SessionOf(const std::string& sample_id) {
  return sample_id.substr(0, sample_id.rfind('/'));
}

std::string CalibrationPathOf(const CandidateSet& set, const std::string& recording) {
  const auto found = set.attributes.find("calibration_file");
  if (found != set.attributes.end() && fs::is_regular_file(found->second)) return found->second;
  if (fs::is_regular_file(recording + "/calibration.yml")) return recording + "/calibration.yml";
  return recording + "/calibration_initial.yml";
}

}  // namespace

// Groups the store's candidates (each CPC candidate is followed by its per-Kinect parts) by sample.
std::map<std::string, std::vector<SceneCandidate>> GroupBySample(const CandidateSet& set,
                                                                 int kinects) {
  std::map<std::string, std::vector<SceneCandidate>> samples;
  SceneCandidate* last = nullptr;
  for (size_t i = 0; i < set.candidates.size(); ++i) {
    const Candidate& candidate = set.candidates[i];
    if (candidate.view == -1) {
      if (candidate.points_in_world.empty()) {
        last = nullptr;
        continue;
      }
      SceneCandidate scene;
      scene.index = int64_t(i);
      scene.cpc = &candidate;
      scene.parts.assign(kinects, nullptr);
      for (const auto& point : candidate.points_in_world)
        scene.floor_xy += point.head<2>().cast<double>();
      scene.floor_xy /= double(candidate.points_in_world.size());
      auto& list = samples[candidate.sample_id];
      list.push_back(scene);
      last = &list.back();
    } else if (last && candidate.sample_id == last->cpc->sample_id && candidate.view >= 1 &&
               candidate.view <= kinects) {
      last->parts[candidate.view - 1] = &candidate;
    }
  }
  return samples;
}

// Runs HOG on every candidate crop and PCL's people detector on every Kinect frame of (at most
// max_frames, chosen by hash) samples of `set`. `keep_images`: samples whose RGB frames are kept.

BaselineScores ScoreBaselines(const CandidateSet& set, const std::string& recording,
                              const std::string& name, const BaselineOptions& options,
                              const PclPeopleDetector& detector, uint64_t seed, int max_frames,
                              const std::set<std::string>& keep_images,
                              std::map<std::string, std::vector<RgbImage>>* images) {
  BaselineScores scores;
  scores.recording = recording;
  const RecordingInfo info = ReadRecordingInfo(scores.recording);
  if (!info.has_oni)
    throw Error(RecordingIniPath(scores.recording) +
                ": has_oni is false (table2 reads RGB from ONI)");
  const std::string calibration_path = CalibrationPathOf(set, scores.recording);
  scores.calibration = ReadCalibration(calibration_path);
  CheckKinectCount(scores.calibration, info.kinect_count, calibration_path);
  scores.kinects = info.kinect_count;

  auto samples = GroupBySample(set, scores.kinects);
  std::vector<std::string> chosen;
  for (const auto& [sample_id, list] : samples) chosen.push_back(sample_id);
  if (int(chosen.size()) > max_frames) {
    std::sort(chosen.begin(), chosen.end(), [&](const std::string& a, const std::string& b) {
      return StableHash(a, seed ^ 0x7AB1E2ULL) < StableHash(b, seed ^ 0x7AB1E2ULL);
    });
    chosen.resize(max_frames);
  }
  const std::set<std::string> wanted(chosen.begin(), chosen.end());
  std::set<std::string> sessions;
  for (const auto& sample_id : wanted) sessions.insert(SessionOf(sample_id));

  HogCropOptions crop;
  crop.min_visible_points = options.min_visible_points;
  static const std::vector<Eigen::Vector3f> kNothingSeen;
  size_t done = 0;
  for (const std::string& session : info.sessions) {
    if (!sessions.count(session)) continue;
    std::vector<std::vector<OniFrame>> frames(scores.kinects);
    for (int k = 0; k < scores.kinects; ++k)
      frames[k] = ReadOni(SessionOniPath(scores.recording, session, k + 1));
    for (size_t f = 0; f < frames[0].size(); ++f) {
      FrameLabel id;
      id.session = session;
      id.frame = int(f);
      const std::string sample_id = id.SampleId();
      if (!wanted.count(sample_id)) continue;
      auto& candidates = samples[sample_id];
      std::vector<std::vector<double>> hog(candidates.size(),
                                           std::vector<double>(scores.kinects, kNoBaselineScore));
      std::vector<std::vector<double>> pcl(candidates.size(),
                                           std::vector<double>(scores.kinects, kNoBaselineScore));
      auto& detections = scores.detections[sample_id];
      for (int k = 0; k < scores.kinects; ++k) {
        if (f >= frames[k].size())
          throw Error(SessionOniPath(scores.recording, session, k + 1) +
                      ": fewer frames than kinect1's");
        const KinectCalibration& kinect = scores.calibration.kinects[k];
        const OniFrame& frame = frames[k][f];
        if (frame.rgb.empty())
          throw Error(SessionOniPath(scores.recording, session, k + 1) + ": no colour stream");
        const RgbImage image{kinect.intrinsics.width, kinect.intrinsics.height, frame.rgb};
        if (keep_images.count(sample_id)) (*images)[sample_id].push_back(image);
        for (size_t c = 0; c < candidates.size(); ++c) {
          const Candidate* part = candidates[c].parts[k];
          const CropBox box = PersonCropBox(candidates[c].cpc->points_in_world, kinect, crop,
                                            part ? &part->points_in_world : &kNothingSeen);
          scores.boxes[std::to_string(scores.rows.size() + c) + "/" + std::to_string(k)] = box;
          const double score = HogCandidateScore(image, box);
          if (std::isfinite(score)) hog[c][k] = score;
        }
        const auto people =
            detector.Detect(CloudFromDepth(frame.depth_mm, frame.rgb, kinect.intrinsics),
                            kinect.intrinsics, GroundPlaneInKinect(kinect.world_from_kinect));
        for (const PersonDetection& person : people) {
          if (!std::isfinite(person.confidence)) continue;
          const Eigen::Vector3d bottom_in_world =
              kinect.world_from_kinect * person.bottom_in_camera.cast<double>();
          detections.push_back({k, bottom_in_world.head<2>(), person.confidence});
          for (size_t c = 0; c < candidates.size(); ++c) {
            if ((candidates[c].floor_xy - bottom_in_world.head<2>()).norm() <=
                options.match_distance_m) {
              pcl[c][k] = std::max(pcl[c][k], person.confidence);
            }
          }
        }
      }
      for (size_t c = 0; c < candidates.size(); ++c) {
        scores.rows.push_back(candidates[c]);
        scores.hog.push_back(hog[c]);
        scores.pcl.push_back(pcl[c]);
      }
      if (++done % 50 == 0)
        spdlog::info("table2 baselines {}: {} / {} frames", name, done, wanted.size());
    }
  }
  spdlog::info("table2 baselines {}: {} frames, {} candidates", name, done, scores.rows.size());
  return scores;
}

double BestF1Threshold(const std::vector<double>& scores, const std::vector<bool>& is_human,
                       double* best_f1) {
  CYLHON_CHECK(scores.size() == is_human.size());
  std::vector<std::pair<double, bool>> sorted;
  int64_t humans = 0;
  for (size_t i = 0; i < scores.size(); ++i) {
    sorted.emplace_back(scores[i], is_human[i]);
    humans += is_human[i];
  }
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  double best = -1, threshold = 0;
  int64_t true_positives = 0, predicted = 0;
  for (size_t i = 0; i < sorted.size(); ++i) {
    true_positives += sorted[i].second;
    ++predicted;
    if (i + 1 < sorted.size() && sorted[i + 1].first == sorted[i].first) continue;  // ties together
    if (sorted[i].first <= kNoBaselineScore) break;
    const double f1 = 2.0 * true_positives / double(humans + predicted);  // 2TP / (2TP + FP + FN)
    if (f1 > best) {
      best = f1;
      threshold = sorted[i].first;
    }
  }
  if (best_f1) *best_f1 = std::max(best, 0.0);
  return threshold;
}

}  // namespace cylhon
