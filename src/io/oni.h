// ONI recordings (OpenNI container): our own writer (OpenNI 1.5's mock-node recorder does not work on
// Debian 12) and a reader through OpenNI2's file driver (sequential: PlaybackControl::seek crashes in
// Debian's build). Facts: docs/ONI-FORMAT.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cylhon {

enum class DepthCodec { kNone, k16zT };

/// \brief One frame: depth in millimetres (0 = no reading) and registered RGB (may be empty).
struct OniFrame {
  std::vector<uint16_t> depth_mm;  // width × height, row-major
  std::vector<uint8_t> rgb;        // width × height × 3 (R, G, B), or empty when there is no colour
  uint64_t timestamp_us = 0;
};

/// \brief What a file holds besides frames.
struct OniStreamInfo {
  int width = 640;
  int height = 480;
  int fps = 30;
  double horizontal_fov_rad = 1.0145;  // Kinect v1 depth camera
  double vertical_fov_rad = 0.7898;
  bool has_color = true;
  DepthCodec depth_codec = DepthCodec::k16zT;
  int jpeg_quality = 90;  // colour stream (JPEG codec)
};

/// \brief Writes an ONI file that OpenNI2's file driver, OpenNI 1.5 and pcl::ONIGrabber read.
/// Written atomically; throws cylhon::Error naming the file on failure.
void WriteOni(const std::string& path, const OniStreamInfo& info, const std::vector<OniFrame>& frames);

/// \brief Reads every frame of an ONI file through OpenNI2 (sequentially). Throws cylhon::Error
/// naming the file for a missing/non-ONI/truncated file, no depth stream, zero frames or a frame of
/// the wrong size.
std::vector<OniFrame> ReadOni(const std::string& path, OniStreamInfo* info = nullptr);

}  // namespace cylhon
