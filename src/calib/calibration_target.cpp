#include "calib/calibration_target.h"

#include <filesystem>

#include "core/error.h"
#include "io/oni.h"
#include "io/recording.h"

namespace cylhon {

std::string InitialCalibrationPath(const std::string& recording) {
  return recording + "/calibration_initial.yml";
}

std::string GroundTruthPath(const std::string& recording) { return recording + "/ground_truth.yml"; }

std::vector<KinectTargetFrames> ReadCalibrationTarget(const std::string& recording, Calibration* initial) {
  const RecordingInfo info = ReadRecordingInfo(recording);
  if (!info.has_calibration_target) {
    throw Error(RecordingIniPath(recording) +
                ": has_calibration_target = false (calibrate needs calibration_target/kinect<i>.oni)");
  }
  const std::string initial_path = InitialCalibrationPath(recording);
  *initial = ReadCalibration(initial_path);
  CheckKinectCount(*initial, info.kinect_count, initial_path);
  // Every file is checked to exist before the (slow) reading starts.
  for (int k = 1; k <= info.kinect_count; ++k) {
    const std::string path = CalibrationOniPath(recording, k);
    if (!std::filesystem::is_regular_file(path)) {
      throw Error(path + ": missing (recording.ini names " + std::to_string(info.kinect_count) + " Kinects)");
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

}  // namespace cylhon
