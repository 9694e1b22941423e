// Reading a recording's calibration-target session (DESIGN §4.3) for Calibrate(): the initial
// calibration and calibration_target/kinect<i>.oni of every Kinect, checked against each other.
#pragma once

#include <string>
#include <vector>

#include "calib/calibrate.h"
#include "io/calibration_file.h"

namespace cylhon {

/// \brief The recording's initial calibration and every Kinect's target frames. Throws
/// cylhon::Error naming the file: recording.ini without a calibration target, a Kinect count that
/// differs from calibration_initial.yml, a missing or unreadable kinect<i>.oni, frames of the wrong
/// size.
std::vector<KinectTargetFrames> ReadCalibrationTarget(const std::string& recording,
                                                      Calibration* initial);

/// \brief Stage B's scene: the first frame of each of the first `count` sessions (all of them when
/// the recording has fewer), every Kinect's depth, from the sessions' ONI files (or, without ONI,
/// their PCD files). Throws cylhon::Error naming the file when it is missing or unreadable, a frame
/// has the wrong size, or the recording has no session.
std::vector<SceneCapture> ReadSceneCaptures(const std::string& recording,
                                            const Calibration& initial, int count);

/// \brief <recording>/calibration_initial.yml and <recording>/ground_truth.yml.
std::string InitialCalibrationPath(const std::string& recording);
std::string GroundTruthPath(const std::string& recording);

}  // namespace cylhon
