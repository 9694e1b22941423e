// WriteOni: our container writer (io/oni_container.h) with the properties OpenNI2, OpenNI 1.5 and
// pcl::ONIGrabber need. ReadOni: validate with our parser, then play through OpenNI2's file driver,
// sequentially (PlaybackControl::seek crashes in Debian's libOniFile).
#include "io/oni.h"

#include <OpenNI.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <chrono>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "io/oni_container.h"
#include "io/oni_player_hold.h"

namespace cylhon {
namespace {

constexpr uint16_t kDeviceMaxDepthMm =
    10000;  // xnDeviceMaxDepth (Kinect v1); 16zT values must be below it
constexpr uint64_t kPixelFormatDepth1mm = 100;  // ONI_PIXEL_FORMAT_DEPTH_1_MM
constexpr uint64_t kPixelFormatRgb888 = 200;    // ONI_PIXEL_FORMAT_RGB888
constexpr uint64_t kXnGrayscale16 = 4;          // OpenNI 1 XN_PIXEL_FORMAT_GRAYSCALE_16_BIT
constexpr uint64_t kXnRgb24 = 1;                // OpenNI 1 XN_PIXEL_FORMAT_RGB24

std::string U32Bytes(std::initializer_list<uint32_t> values) {
  std::string bytes;
  for (uint32_t v : values) {
    for (int i = 0; i < 4; ++i) bytes.push_back(char((v >> (8 * i)) & 0xFF));
  }
  return bytes;
}

/// The properties OpenNI2's recorder writes for every node (order as in OniRecorder::onAttach).
void WriteCommonProperties(oni::ContainerWriter* writer, uint32_t node, const OniStreamInfo& info,
                           uint64_t bytes_per_pixel, bool is_depth) {
  const uint32_t w = uint32_t(info.width), h = uint32_t(info.height), fps = uint32_t(info.fps);
  writer->AddInt(node, "oniRequiredFrameSize", uint64_t(w) * h * bytes_per_pixel);
  writer->AddInt(node, "xnIsGenerating", 1);
  if (is_depth) writer->AddInt(node, "xnDeviceMaxDepth", kDeviceMaxDepthMm);
  writer->AddInt(node, "xnSupportedMapOutputModesCount", 1);
  const std::string mode = U32Bytes({w, h, fps});
  writer->AddGeneral(node, "xnSupportedMapOutputModes", mode.data(), mode.size());
  writer->AddGeneral(node, "xnMapOutputMode", mode.data(), mode.size());
  // XnSupportedPixelFormats bit field: bit 0 RGB24, bit 3 Grayscale16.
  const std::string supported = U32Bytes({is_depth ? 0x08u : 0x01u});
  writer->AddGeneral(node, "xnSupportedPixelFormats", supported.data(), supported.size());
  writer->AddInt(node, "xnPixelFormat", is_depth ? kXnGrayscale16 : kXnRgb24);
  writer->AddInt(node, "oniPixelFormat", is_depth ? kPixelFormatDepth1mm : kPixelFormatRgb888);
  std::string fov(16, '\0');
  std::memcpy(&fov[0], &info.horizontal_fov_rad, 8);
  std::memcpy(&fov[8], &info.vertical_fov_rad, 8);
  writer->AddGeneral(node, "xnFOV", fov.data(), fov.size());
  writer->AddInt(node, "Cropping", 1);
  const std::string cropping(
      12, '\0');  // {i32 enabled = 0; u16 x, y, w, h}: without it frames are dropped
  writer->AddGeneral(node, "xnCropping", cropping.data(), cropping.size());
  writer->AddInt(node, "Mirror", 1);
  writer->AddInt(node, "xnMirror", 0);
}

/// PS1080 depth properties (Kinect v1 values, ONI-FORMAT.md) that OpenNI 1 and pcl::ONIGrabber
/// read: focal length in pixels at 1280x1024 = ZPD / ZPPS, baseline = LDDIS (cm).
void WritePs1080Properties(oni::ContainerWriter* writer, uint32_t node) {
  writer->AddInt(node, "ZPD", 120);
  writer->AddReal(node, "ZPPS", 0.1042);
  writer->AddReal(node, "LDDIS", 7.5);
  writer->AddInt(node, "ShadowValue", 0);
  writer->AddInt(node, "NoSampleValue", 0);
  writer->AddInt(node, "ConstShift", 200);
  writer->AddInt(node, "ParamCoeff", 4);
  writer->AddInt(node, "ShiftScale", 10);
  writer->AddInt(node, "MaxShift", 2047);
  writer->AddInt(node, "PixelSizeFactor", 1);
  writer->AddReal(node, "DCRCDIS", 2.4);
}

std::vector<uint8_t> EncodeJpeg(const std::string& path, const OniStreamInfo& info,
                                const std::vector<uint8_t>& rgb) {
  cv::Mat rgb_image(info.height, info.width, CV_8UC3, const_cast<uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb_image, bgr, cv::COLOR_RGB2BGR);
  std::vector<uint8_t> jpeg;
  if (!cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, info.jpeg_quality})) {
    throw Error(path + ": JPEG encoding of a colour frame failed");
  }
  return jpeg;
}

// Said once per process: the recording closes as before the hold existed (a rare crash remains).
void WarnPlayerNotHeldOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    spdlog::warn("OpenNI2's file player did not reach its sleep within 2 s: its streams are "
                 "closed without holding it (io/oni_player_hold.h)");
  });
}

std::mutex& OpenNiMutex() {
  static std::mutex mutex;
  return mutex;
}

/// OpenNI2 is initialised once per process (and never shut down: other readers may follow).
void InitializeOpenNiOnce(const std::string& path) {
  static bool initialized = false;
  if (initialized) return;
  if (openni::OpenNI::initialize() != openni::STATUS_OK) {
    throw Error(path + ": OpenNI2 initialisation failed: " + openni::OpenNI::getExtendedError());
  }
  initialized = true;
}

}  // namespace

void WriteOni(const std::string& path, const OniStreamInfo& info,
              const std::vector<OniFrame>& frames) {
  if (info.width <= 0 || info.height <= 0 || info.fps <= 0) {
    throw Error(path + ": bad stream info " + std::to_string(info.width) + "x" +
                std::to_string(info.height) + " @" + std::to_string(info.fps) +
                " fps (expected positive values)");
  }
  if (frames.empty()) throw Error(path + ": no frames to write (an ONI file needs at least one)");
  const size_t pixels = size_t(info.width) * size_t(info.height);
  const bool with_color = info.has_color && !frames.front().rgb.empty();
  bool explicit_timestamps = false;
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string at = path + ": frame " + std::to_string(i);
    if (frames[i].depth_mm.size() != pixels) {
      throw Error(at + ": " + std::to_string(frames[i].depth_mm.size()) +
                  " depth values (expected " + std::to_string(pixels) + ")");
    }
    if (with_color && frames[i].rgb.size() != pixels * 3) {
      throw Error(at + ": " + std::to_string(frames[i].rgb.size()) + " RGB bytes (expected " +
                  std::to_string(pixels * 3) + ")");
    }
    if (info.depth_codec == DepthCodec::k16zT) {
      for (uint16_t d : frames[i].depth_mm) {
        if (d >= kDeviceMaxDepthMm) {
          throw Error(at + ": depth " + std::to_string(d) + " mm (16zT needs values below " +
                      std::to_string(kDeviceMaxDepthMm) + " mm)");
        }
      }
    }
    if (frames[i].timestamp_us != 0) explicit_timestamps = true;
    if (i > 0 && explicit_timestamps && frames[i].timestamp_us <= frames[i - 1].timestamp_us) {
      throw Error(at + ": timestamp " + std::to_string(frames[i].timestamp_us) +
                  " us not after the previous frame's");
    }
  }

  // The container is made in memory and written by WriteBytesAtomically, which checks every write.
  std::ostringstream out(std::ios::binary);
  {
    oni::ContainerWriter writer(out);
    const uint32_t codec =
        info.depth_codec == DepthCodec::kNone ? oni::kCodecNone : oni::kCodec16zT;
    const uint32_t depth_node = writer.AddNode("Depth", oni::NodeType::kDepth, codec);
    WriteCommonProperties(&writer, depth_node, info, 2, true);
    WritePs1080Properties(&writer, depth_node);
    uint32_t color_node = 0;
    if (with_color) {
      color_node = writer.AddNode("Image", oni::NodeType::kImage, oni::kCodecJpeg);
      WriteCommonProperties(&writer, color_node, info, 3, false);
    }
    writer.BeginData();
    for (size_t i = 0; i < frames.size(); ++i) {
      // Without explicit timestamps: frame i at i / fps seconds (as the recorder's 33333, 66667,
      // ...).
      const uint64_t ts = explicit_timestamps
                              ? frames[i].timestamp_us
                              : uint64_t(std::llround(double(i) * 1e6 / double(info.fps)));
      const std::vector<uint16_t>& depth = frames[i].depth_mm;
      if (info.depth_codec == DepthCodec::kNone) {
        writer.AddFrame(depth_node, ts, depth.data(),
                        depth.size() * 2);  // little-endian host (x86/arm)
      } else {
        const std::vector<uint8_t> payload =
            oni::Encode16zT(depth.data(), depth.size(), kDeviceMaxDepthMm);
        writer.AddFrame(depth_node, ts, payload.data(), payload.size());
      }
      if (with_color) {
        const std::vector<uint8_t> jpeg = EncodeJpeg(path, info, frames[i].rgb);
        writer.AddFrame(color_node, ts, jpeg.data(), jpeg.size());
      }
    }
    writer.Finish();
  }
  WriteBytesAtomically(path, out.str());
}

std::vector<OniFrame> ReadOni(const std::string& path, OniStreamInfo* info) {
  // 1. Our own validation, so that a bad file is an Error naming it rather than an OpenNI crash.
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path + ": cannot open ONI file (missing or unreadable)");
  const uint64_t size = uint64_t(in.tellg());
  const oni::Container container = oni::ParseContainer(in, size, path);
  oni::ValidateDepthStream(container, in, path);
  const oni::ContainerNode& depth_node = *container.FindNode(oni::NodeType::kDepth);
  int width = 0, height = 0, fps = 0;
  depth_node.MapOutputMode(&width, &height, &fps);
  const size_t pixels = size_t(width) * size_t(height);
  const oni::ContainerNode* color_node = container.FindNode(oni::NodeType::kImage);
  if (color_node != nullptr) {
    int cw = 0, ch = 0, cfps = 0;
    if (!color_node->MapOutputMode(&cw, &ch, &cfps) || cw != width || ch != height) {
      throw Error(path + ": colour node's map output mode is missing or differs from depth " +
                  std::to_string(width) + "x" + std::to_string(height) +
                  " (registered RGB expected)");
    }
    if (color_node->frames.size() != depth_node.frames.size()) {
      throw Error(path + ": " + std::to_string(color_node->frames.size()) + " colour frames for " +
                  std::to_string(depth_node.frames.size()) + " depth frames");
    }
    for (size_t i = 0; i < color_node->frames.size(); ++i) {
      // A JPEG frame starts with SOI (FF D8) and ends with EOI (FF D9); checked here so that
      // libjpeg inside OpenNI2 never sees a cut frame.
      const oni::FrameRecord& frame = color_node->frames[i];
      uint8_t head[2] = {0, 0}, tail[2] = {0, 0};
      if (color_node->codec == oni::kCodecJpeg && frame.payload_size >= 4) {
        in.seekg(std::streamoff(frame.payload_offset));
        in.read(reinterpret_cast<char*>(head), 2);
        in.seekg(std::streamoff(frame.payload_offset + frame.payload_size - 2));
        in.read(reinterpret_cast<char*>(tail), 2);
      }
      const bool ok =
          color_node->codec == oni::kCodecJpeg
              ? in && head[0] == 0xFF && head[1] == 0xD8 && tail[0] == 0xFF && tail[1] == 0xD9
              : color_node->codec == oni::kCodecNone && frame.payload_size == pixels * 3;
      if (!ok) {
        throw Error(path + ": colour frame " + std::to_string(i + 1) + " (offset " +
                    std::to_string(frame.record_offset) + ") is not a complete " +
                    oni::CodecName(color_node->codec) + " " + std::to_string(width) + "x" +
                    std::to_string(height) + " RGB image");
      }
    }
  }
  in.close();

  // 2. Play it through OpenNI2's file driver, one frame per readFrame (speed -1 = manual), no
  // seeking.
  std::lock_guard<std::mutex> lock(OpenNiMutex());
  InitializeOpenNiOnce(path);
  openni::Device device;
  if (device.open(path.c_str()) != openni::STATUS_OK) {
    throw Error(path + ": OpenNI2 cannot open it: " + openni::OpenNI::getExtendedError());
  }
  struct Closer {
    openni::Device& device;
    openni::VideoStream depth, color;
    ~Closer() {
      depth.stop();
      color.stop();
      {
        // Debian's libOniFile player thread walks its stream list without a lock between its
        // 10 ms sleeps once every stream is stopped: it is held at its next sleep while the
        // streams go (io/oni_player_hold.h).
        OniPlayerHold hold;
        if (!hold.WaitHeld(std::chrono::seconds(2))) WarnPlayerNotHeldOnce();
        depth.destroy();
        color.destroy();
      }
      device.close();
    }
  } streams{device, {}, {}};
  openni::PlaybackControl* playback = device.getPlaybackControl();
  if (playback == nullptr) throw Error(path + ": OpenNI2 opened it but not as a recording");
  playback->setRepeatEnabled(false);
  playback->setSpeed(-1.0f);
  if (streams.depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    throw Error(path + ": OpenNI2 finds no depth stream: " + openni::OpenNI::getExtendedError());
  }
  const bool with_color = color_node != nullptr && device.hasSensor(openni::SENSOR_COLOR) &&
                          streams.color.create(device, openni::SENSOR_COLOR) == openni::STATUS_OK;
  if (color_node != nullptr && !with_color) {
    throw Error(path +
                ": OpenNI2 cannot open the colour stream: " + openni::OpenNI::getExtendedError());
  }
  const int frame_count = playback->getNumberOfFrames(streams.depth);
  if (frame_count != int(depth_node.frames.size())) {
    throw Error(path + ": OpenNI2 reports " + std::to_string(frame_count) +
                " depth frames, the file holds " + std::to_string(depth_node.frames.size()));
  }
  if (streams.depth.start() != openni::STATUS_OK ||
      (with_color && streams.color.start() != openni::STATUS_OK)) {
    throw Error(path + ": OpenNI2 cannot start the streams: " + openni::OpenNI::getExtendedError());
  }

  std::vector<OniFrame> frames(static_cast<size_t>(frame_count));
  openni::VideoFrameRef frame;
  auto read = [&](openni::VideoStream& stream, const char* what, int index) {
    openni::VideoStream* pointer = &stream;
    int ready = -1;
    if (openni::OpenNI::waitForAnyStream(&pointer, 1, &ready, 10000) != openni::STATUS_OK ||
        stream.readFrame(&frame) != openni::STATUS_OK || !frame.isValid()) {
      throw Error(path + ": OpenNI2 delivered no " + std::string(what) + " frame " +
                  std::to_string(index + 1) + " of " + std::to_string(frame_count) + ": " +
                  openni::OpenNI::getExtendedError());
    }
    if (frame.getWidth() != width || frame.getHeight() != height) {
      throw Error(path + ": " + what + " frame " + std::to_string(index + 1) + " is " +
                  std::to_string(frame.getWidth()) + "x" + std::to_string(frame.getHeight()) +
                  " (expected " + std::to_string(width) + "x" + std::to_string(height) + ")");
    }
  };
  for (int i = 0; i < frame_count; ++i) {
    read(streams.depth, "depth", i);
    if (size_t(frame.getDataSize()) < pixels * 2)
      throw Error(path + ": depth frame " + std::to_string(i + 1) + " too small");
    frames[i].depth_mm.resize(pixels);
    const auto* rows = static_cast<const uint8_t*>(frame.getData());
    for (int y = 0; y < height; ++y) {
      std::memcpy(&frames[i].depth_mm[size_t(y) * width],
                  rows + size_t(y) * frame.getStrideInBytes(), size_t(width) * 2);
    }
    frames[i].timestamp_us = frame.getTimestamp();
    if (with_color) {
      read(streams.color, "colour", i);
      if (size_t(frame.getDataSize()) < pixels * 3)
        throw Error(path + ": colour frame " + std::to_string(i + 1) + " too small");
      frames[i].rgb.resize(pixels * 3);
      const auto* color_rows = static_cast<const uint8_t*>(frame.getData());
      for (int y = 0; y < height; ++y) {
        std::memcpy(&frames[i].rgb[size_t(y) * width * 3],
                    color_rows + size_t(y) * frame.getStrideInBytes(), size_t(width) * 3);
      }
    }
  }
  frame.release();

  if (info != nullptr) {
    info->width = width;
    info->height = height;
    info->fps = streams.depth.getVideoMode().getFps();
    info->horizontal_fov_rad = streams.depth.getHorizontalFieldOfView();
    info->vertical_fov_rad = streams.depth.getVerticalFieldOfView();
    info->has_color = with_color;
    info->depth_codec = depth_node.codec == oni::kCodecNone ? DepthCodec::kNone : DepthCodec::k16zT;
  }
  return frames;
}

}  // namespace cylhon
