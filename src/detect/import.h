// `cylhon import`: a recording folder (io/recording.h) from a user's own captures — per Kinect one
// ONI file or PCD files (one organized cloud per frame, in the order given) — with a calibration
// file (io/calibration_file.h) or, for one Kinect without one, the floor estimated in its first
// frame. No labels.csv: reconstruct, describe and detect run without it.
#pragma once

#include <string>
#include <vector>

#include "cpc/reconstruct.h"

namespace cylhon {

/// \brief What to import.
struct ImportInputs {
  std::vector<std::vector<std::string>>
      kinect_files;              // [k]: Kinect k+1's one .oni, or its .pcd frames
  std::string calibration_path;  // a calibration YAML with one node per Kinect, or "" (none)
  bool estimate_floor = false;   // one Kinect, no calibration: world = the floor found in frame 0
  std::string session = "capture";  // the session folder name under sessions/
};

/// \brief What was written.
struct ImportSummary {
  int kinects = 0;
  int frames = 0;              // per Kinect
  bool oni = false;            // ONI files (else PCD)
  std::string calibration;     // where the calibration came from (the file, or the floor estimate)
  double camera_height_m = 0;  // --estimate-floor: Kinect 1's height above the floor found
};

/// \brief Validates every input, then writes `out_dir` (recording.ini, calibration_initial.yml,
/// sessions/<session>/kinect<i>.oni or kinect<i>_<frame>.pcd) under a temporary name renamed at the
/// end. `options` gives the depth range and the floor estimate's thresholds. Throws cylhon::Error
/// naming the file for an unreadable or unknown-type file, PCD frames of different sizes, frame
/// counts that differ between Kinects, a calibration with another Kinect count or image size, a
/// missing calibration, or `out_dir` already existing; nothing is left behind then.
ImportSummary ImportRecording(const ImportInputs& inputs, const std::string& out_dir,
                              const ReconstructOptions& options = ReconstructOptions());

/// \brief Pin-hole intrinsics fitted to an organized cloud (u = fx x/z + cx, v = fy y/z + cy by
/// least squares over its finite points). Throws cylhon::Error naming `name` when too few points
/// fit or the residual shows the cloud is not one pin-hole camera's.
Intrinsics FitIntrinsics(const OrganizedView& view, const std::string& name);

}  // namespace cylhon
