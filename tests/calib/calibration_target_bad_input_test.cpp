#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "calib/calibration_target.h"
#include "calib/synthetic_target.h"
#include "core/error.h"
#include "io/oni.h"
#include "io/recording.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

// A recording folder with recording.ini and calibration_initial.yml for `kinects` Kinects.
std::string MakeRecording(const std::string& name, int kinects_in_ini, int kinects_in_calibration) {
  const std::string folder =
      (fs::temp_directory_path() / ("cylhon_calib_" + name + "_" + std::to_string(::getpid())))
          .string();
  fs::remove_all(folder);
  fs::create_directories(folder + "/calibration_target");
  RecordingInfo info;
  info.kinect_count = kinects_in_ini;
  info.has_oni = true;
  info.sessions = {"s1"};
  WriteRecordingInfo(folder, info);
  WriteCalibration(InitialCalibrationPath(folder),
                   MakeRingRig(kinects_in_calibration, 0, 2.5, 0.15, 1).truth);
  return folder;
}

std::string ErrorOf(const std::string& recording) {
  Calibration initial;
  try {
    ReadCalibrationTarget(recording, &initial);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(CalibrationTargetBadInput, KinectCountMismatchNamesTheCalibrationFile) {
  const std::string recording = MakeRecording("count", 3, 2);
  const std::string error = ErrorOf(recording);
  EXPECT_NE(error.find("calibration_initial.yml"), std::string::npos) << error;
  fs::remove_all(recording);
}

TEST(CalibrationTargetBadInput, MissingKinectFileIsNamed) {
  const std::string recording = MakeRecording("missing", 3, 3);
  std::ofstream(CalibrationOniPath(recording, 1)) << "x";
  const std::string error = ErrorOf(recording);
  EXPECT_NE(error.find("kinect2.oni"), std::string::npos) << error;
  EXPECT_NE(error.find("missing"), std::string::npos) << error;
  fs::remove_all(recording);
}

TEST(CalibrationTargetBadInput, CorruptOniIsNamed) {
  const std::string recording = MakeRecording("corrupt", 2, 2);
  for (int k = 1; k <= 2; ++k) std::ofstream(CalibrationOniPath(recording, k)) << "not an oni file";
  const std::string error = ErrorOf(recording);
  EXPECT_NE(error.find("kinect1.oni"), std::string::npos) << error;
  fs::remove_all(recording);
}

TEST(CalibrationTargetBadInput, MissingSceneFileIsNamed) {
  // Stage B's scene: the first session's kinect1.oni does not exist.
  const std::string recording = MakeRecording("scene", 2, 2);
  const Calibration initial = ReadCalibration(InitialCalibrationPath(recording));
  std::string error;
  try {
    ReadSceneCaptures(recording, initial, 1);
  } catch (const Error& caught) {
    error = caught.what();
  }
  EXPECT_NE(error.find("s1/kinect1.oni"), std::string::npos) << error;
  fs::remove_all(recording);
}

TEST(CalibrationTargetBadInput, MissingRecordingIniIsNamed) {
  const std::string error = ErrorOf("/nonexistent/cylhon_recording");
  EXPECT_NE(error.find("recording.ini"), std::string::npos) << error;
}

}  // namespace
}  // namespace cylhon
