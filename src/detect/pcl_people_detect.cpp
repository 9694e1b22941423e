// `cylhon detect --method pcl-people` (detect/detect.h): PCL's people detector on each Kinect's
// organized cloud of every frame, its detections on the world floor; the Kinects merged by NMS.
#include <cmath>
#include <ctime>
#include <filesystem>
#include <map>

#include "baselines/pcl_people.h"
#include "core/error.h"
#include "core/log.h"
#include "detect/detect.h"
#include "io/oni.h"
#include "io/recording.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

// One Kinect's frame as PCL's detector takes it: organized XYZRGB in the camera frame.
using KinectFrames = std::vector<OrganizedCloud>;  // [frame]

// Every frame of one Kinect of one session: from the ONI (raw depth, as table2 back-projects it,
// + RGB) or the PCD files.
KinectFrames ReadKinectFrames(const std::string& recording_dir, const RecordingInfo& info,
                              const std::string& session, int kinect,
                              const KinectCalibration& calibration) {
  KinectFrames frames;
  const Intrinsics& intrinsics = calibration.intrinsics;
  if (info.has_oni) {
    const std::string path = SessionOniPath(recording_dir, session, kinect + 1);
    if (!fs::is_regular_file(path)) throw Error(path + ": missing (pcl-people reads each Kinect)");
    OniStreamInfo stream;
    std::vector<OniFrame> oni = ReadOni(path, &stream);
    if (stream.width != intrinsics.width || stream.height != intrinsics.height)
      throw Error(path + ": depth stream is " + std::to_string(stream.width) + "x" +
                  std::to_string(stream.height) + " but the calibration says " +
                  std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height));
    for (OniFrame& frame : oni) {
      frames.push_back(CloudFromDepth(frame.depth_mm, frame.rgb, intrinsics));
      frame = OniFrame();
    }
    return frames;
  }
  for (int f = 0;; ++f) {
    const std::string path = SessionPcdPath(recording_dir, session, kinect + 1, f);
    if (!fs::is_regular_file(path)) {
      if (f == 0) throw Error(path + ": missing (pcl-people reads each Kinect)");
      break;
    }
    PcdReadOptions options;
    options.allow_all_nan = true;
    frames.push_back(ReadOrganizedPcd(path, options));
    if (frames.back().width != intrinsics.width || frames.back().height != intrinsics.height)
      throw Error(path + ": cloud is " + std::to_string(frames.back().width) + "x" +
                  std::to_string(frames.back().height) + " but the calibration says " +
                  std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height));
  }
  return frames;
}

}  // namespace

std::vector<DetectionRow> DetectPclPeopleEachKinect(const std::string& recording_dir,
                                                    const Calibration& calibration,
                                                    const std::string& calibration_name,
                                                    double min_confidence, const Shard& shard,
                                                    DetectStats* stats) {
  const RecordingInfo info = ReadRecordingInfo(recording_dir);
  CheckKinectCount(calibration, info.kinect_count, calibration_name);
  if (!info.has_oni && !info.has_pcd)
    throw Error(RecordingIniPath(recording_dir) + ": neither has_oni nor has_pcd is true");
  const PclPeopleDetector detector;  // PCL's SVM, vendored in data/pcl/
  const int kinects = info.kinect_count;
  DetectStats local;
  std::vector<DetectionRow> rows;
  size_t frame_number = 0;  // across sessions, for the shard (as ForEachRecordingFrame)
  bool warned_no_colour = false;
  for (const std::string& session : info.sessions) {
    std::vector<KinectFrames> frames(kinects);
    for (int k = 0; k < kinects; ++k) {
      frames[k] = ReadKinectFrames(recording_dir, info, session, k, calibration.kinects[size_t(k)]);
      if (frames[k].size() != frames[0].size())
        throw Error((info.has_oni ? SessionOniPath(recording_dir, session, k + 1)
                                  : SessionPcdPath(recording_dir, session, k + 1, 0)) +
                    ": " + std::to_string(frames[k].size()) + " frames but kinect1 has " +
                    std::to_string(frames[0].size()));
    }
    for (size_t f = 0; f < frames[0].size(); ++f, ++frame_number) {
      if (!shard.Owns(frame_number)) continue;
      ++local.frames;
      const std::clock_t start = std::clock();
      for (int k = 0; k < kinects; ++k) {
        const KinectCalibration& kinect = calibration.kinects[size_t(k)];
        const OrganizedCloud& cloud = frames[k][f];
        if (cloud.rgb.empty() && !warned_no_colour) {
          spdlog::warn("pcl-people: {} has no colour: PCL's HOG sees a black image", session);
          warned_no_colour = true;
        }
        const auto people = detector.Detect(cloud, kinect.intrinsics,
                                            GroundPlaneInKinect(kinect.world_from_kinect));
        local.pcl_clusters += people.size();
        for (const PersonDetection& person : people) {
          if (!std::isfinite(person.confidence) || person.confidence < min_confidence) continue;
          const Eigen::Vector3d bottom_in_world =
              kinect.world_from_kinect * person.bottom_in_camera.cast<double>();
          DetectionRow row;
          row.session = session;
          row.frame = int(f);
          row.method = DetectMethod::kPclPeople;
          row.kinect = k;
          row.detection.x_m = bottom_in_world.x();
          row.detection.y_m = bottom_in_world.y();
          row.detection.score = person.confidence;
          row.detection.facing_deg = NAN;  // PCL estimates no facing
          row.detection.points = person.points;
          rows.push_back(row);
        }
        frames[k][f] = OrganizedCloud();
      }
      local.seconds_score += static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    }
  }
  if (stats != nullptr) *stats = local;
  return rows;
}

std::vector<DetectionRow> MergeKinects(const std::vector<DetectionRow>& rows, double nms_radius_m) {
  std::vector<DetectionRow> merged;
  for (size_t begin = 0; begin < rows.size();) {
    size_t end = begin;
    std::vector<Detection> frame;
    while (end < rows.size() && rows[end].session == rows[begin].session &&
           rows[end].frame == rows[begin].frame) {
      frame.push_back(rows[end].detection);
      ++end;
    }
    for (const Detection& kept : SuppressNonMaxima(frame, nms_radius_m, -INFINITY)) {
      DetectionRow row = rows[begin];
      row.detection = kept;
      row.kinect = -1;
      merged.push_back(row);
    }
    begin = end;
  }
  return merged;
}

}  // namespace cylhon
