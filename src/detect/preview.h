// `cylhon detect --preview DIR`: a picture per frame of what was found. One PNG
// holds, left to right, each Kinect's RGB image (or its depth in grey when the recording has no
// colour) at its own resolution with every detection's cylinder drawn in it, then a top view of
// the frame's cloud after floor/wall removal with each detection's footprint and facing arrow.
//
// The cylinder is the descriptor's: radius_m around the vertical through the detection's floor
// (x_m, y_m), from z = 0 to height_m. Drawn: its bottom and top circles, the two silhouette
// lines seen from the Kinect, a short facing line on the floor and the score. facing_deg is the
// hypothesis's world azimuth of the front about +z, 0° = world +x, 90° = world +y (descriptor.h:
// azimuth zero of the cylinder; the simulator's yaw_deg and labels.csv's frontal_deg alike).
// Colours go with the score: red at min_score, through yellow, to green at 1.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cpc/organized_view.h"
#include "detect/scan.h"
#include "io/calibration_file.h"

namespace cylhon {

/// \brief What the preview draws with.
struct PreviewOptions {
  double radius_m = 0.5;   // the cylinder (the [descriptor] radius_m)
  double height_m = 2.0;   // the cylinder (the [descriptor] height_m)
  double min_score = 0.5;  // the score drawn red; 1 is green (the [scan] min_score)
  int top_view_px = 480;   // the top view's edge (it fits the cloud, the Kinects, the detections)
  /// \brief "" when fine, else what is wrong naming the field.
  std::string Check() const;
};

/// \brief One Kinect's registered RGB image of a frame (same pixel grid as its depth), R, G, B
/// row-major; empty when the recording has no colour (then the depth is drawn in grey).
struct KinectImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
};

/// \brief Reads the RGB of a recording's frames: ONI colour streams, or the PCD files' rgb field
/// (an all-black PCD, as a depth-only writer leaves it, counts as no colour). An ONI file is
/// decoded whole: the asked frame and the max_cached_frames - 1 after it are kept, so frames read
/// in order decode each file about once without holding a long session's RGB.
class RecordingImages {
 public:
  /// \brief Throws cylhon::Error as ReadRecordingInfo does.
  RecordingImages(std::string recording_dir, int max_cached_frames);
  /// \brief Every Kinect's image of frame `frame` (0-based within the session). Throws
  /// cylhon::Error naming the file when it cannot be read or has no such frame.
  std::vector<KinectImage> Read(const std::string& session, int frame);

 private:
  std::string recording_dir_;
  int max_cached_frames_ = 1;
  int kinect_count_ = 0;
  bool has_oni_ = false;
  std::string cached_session_;
  int cached_first_ = 0;                          // the frame cached_[k][0] is
  std::vector<std::vector<KinectImage>> cached_;  // [kinect][frame - cached_first_]
};

/// \brief The preview of one frame as PNG bytes (no disk access). views[k] and images[k] are
/// Kinect k+1's (images may be shorter than views or hold empty rgb: that Kinect's depth is drawn
/// in grey); points_in_world is the cloud after floor/wall removal. Layout: Kinect k's tile at
/// x = the widths of the tiles before it, y = 0, unscaled; the top view of top_view_px square at
/// the right. Throws cylhon::Error when an image's size differs from its view's.
std::string RenderDetectionPreview(const std::vector<OrganizedView>& views,
                                   const std::vector<KinectImage>& images,
                                   const std::vector<Eigen::Vector3f>& points_in_world,
                                   const std::vector<Detection>& detections,
                                   const Calibration& calibration, const PreviewOptions& options,
                                   const std::string& caption);

/// \brief The preview's file name for a frame: "<session>_f<frame, 4 digits>.png".
std::string PreviewFileName(const std::string& session, int frame);

}  // namespace cylhon
