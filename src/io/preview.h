// A contact sheet of one capture, so a person can look at a recording: per Kinect its depth (colour
// mapped, black = no reading) and RGB, and a top view of the fused cloud (calibration.yml when present,
// else calibration_initial.yml), points coloured by height.
#pragma once

#include <string>

namespace cylhon {

/// \brief Writes a PNG contact sheet of frame `frame` of session `session` (empty: the first session).
/// Throws cylhon::Error naming the file when the recording cannot be read.
void WriteRecordingPreview(const std::string& recording_dir, const std::string& session, int frame,
                           const std::string& png_path);

}  // namespace cylhon
