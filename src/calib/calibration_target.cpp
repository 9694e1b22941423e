#include "calib/calibration_target.h"

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "io/oni.h"
#include "io/pcd.h"
#include "io/recording.h"

namespace cylhon {

std::string InitialCalibrationPath(const std::string& recording) {
  return recording + "/calibration_initial.yml";
}

std::string GroundTruthPath(const std::string& recording) {
  return recording + "/ground_truth.yml";
}

std::vector<KinectTargetFrames> ReadCalibrationTarget(const std::string& recording,
                                                      Calibration* initial) {
  const RecordingInfo info = ReadRecordingInfo(recording);
  if (!info.has_calibration_target) {
    throw Error(
        RecordingIniPath(recording) +
        ": has_calibration_target = false (calibrate needs calibration_target/kinect<i>.oni)");
  }
  const std::string initial_path = InitialCalibrationPath(recording);
  *initial = ReadCalibration(initial_path);
  CheckKinectCount(*initial, info.kinect_count, initial_path);
  // Every file is checked to exist before the (slow) reading starts.
  for (int k = 1; k <= info.kinect_count; ++k) {
    const std::string path = CalibrationOniPath(recording, k);
    if (!std::filesystem::is_regular_file(path)) {
      throw Error(path + ": missing (recording.ini names " + std::to_string(info.kinect_count) +
                  " Kinects)");
    }
  }
  std::vector<KinectTargetFrames> frames_per_kinect;
  for (int k = 1; k <= info.kinect_count; ++k) {
    KinectTargetFrames frames;
    frames.source = CalibrationOniPath(recording, k);
    OniStreamInfo stream;
    std::vector<OniFrame> oni_frames = ReadOni(frames.source, &stream);
    const Intrinsics& intrinsics = initial->kinects[k - 1].intrinsics;
    if (stream.width != intrinsics.width || stream.height != intrinsics.height) {
      throw Error(frames.source + ": frames are " + std::to_string(stream.width) + "x" +
                  std::to_string(stream.height) + " but " + initial_path + " gives kinect" +
                  std::to_string(k) + " " + std::to_string(intrinsics.width) + "x" +
                  std::to_string(intrinsics.height));
    }
    for (OniFrame& frame : oni_frames) frames.depth_mm.push_back(std::move(frame.depth_mm));
    frames_per_kinect.push_back(std::move(frames));
  }
  return frames_per_kinect;
}

std::vector<SceneCapture> ReadSceneCaptures(const std::string& recording,
                                            const Calibration& initial, int count) {
  const RecordingInfo info = ReadRecordingInfo(recording);
  if (info.sessions.empty()) {
    throw Error(RecordingIniPath(recording) + ": sessions is empty (stage B needs scene frames)");
  }
  CheckKinectCount(initial, info.kinect_count, InitialCalibrationPath(recording));
  std::vector<SceneCapture> captures;
  for (size_t s = 0; s < info.sessions.size() && static_cast<int>(s) < count; ++s) {
    SceneCapture capture;
    for (int k = 1; k <= info.kinect_count; ++k) {
      const Intrinsics& intrinsics = initial.kinects[k - 1].intrinsics;
      const size_t pixels = static_cast<size_t>(intrinsics.width) * intrinsics.height;
      std::string path;
      std::vector<uint16_t> depth_mm;
      if (info.has_oni) {
        path = SessionOniPath(recording, info.sessions[s], k);
        // ReadOni reads a file whole (sequentially); a session holds a few frames.
        std::vector<OniFrame> frames = ReadOni(path);
        depth_mm = std::move(frames.front().depth_mm);
      } else {
        path = SessionPcdPath(recording, info.sessions[s], k, 0);
        const OrganizedCloud cloud = ReadOrganizedPcd(path);
        depth_mm.assign(cloud.size(), 0);
        for (size_t i = 0; i < cloud.size() && i < pixels; ++i) {
          const float z_m = cloud.points_in_camera[i].z();
          if (std::isfinite(z_m) && z_m > 0 && z_m < 65.0f)
            depth_mm[i] = static_cast<uint16_t>(std::lround(z_m * 1e3f));
        }
      }
      if (depth_mm.size() != pixels) {
        throw Error(path + ": frames have " + std::to_string(depth_mm.size()) + " pixels but " +
                    InitialCalibrationPath(recording) + " gives kinect" + std::to_string(k) + " " +
                    std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height));
      }
      capture.depth_mm.push_back(std::move(depth_mm));
    }
    capture.source = recording + "/sessions/" + info.sessions[s];
    captures.push_back(std::move(capture));
  }
  return captures;
}

}  // namespace cylhon
