// ONI writer/reader: our 16z/16zT codecs against OpenNI2's recorder, OpenNI2 reading our files back
// pixel-exact, colour within JPEG tolerance, deterministic bytes, pcl::ONIGrabber (OpenNI 1) on our
// file.
#include "io/oni.h"

#include <gtest/gtest.h>
#include <pcl/io/oni_grabber.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/rng.h"
#include "io/oni_container.h"
#include "io/oni_player_hold.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

// data/oni/oni_reference.tar.xz (see its PROVENANCE.md), unpacked into the build tree by CMake.
const std::string kOniDir = std::string(CYLHON_BUILD_DATA_DIR) + "/oni";
const std::string kReferenceOni = kOniDir + "/openni2_recorder_depth_16zT_5frames.oni";
const std::string kReferenceRaw = kOniDir + "/depth_frames_640x480x5_uint16le.raw";

std::string TempDir() { return testing::ProgramTempDir("oni_test"); }

using testing::ReadBytes;

/// The reference raw frames (little-endian uint16, as this host).
std::vector<uint16_t> ReadReferenceRaw() {
  const std::string bytes = ReadBytes(kReferenceRaw);
  std::vector<uint16_t> values(bytes.size() / 2);
  std::memcpy(values.data(), bytes.data(), values.size() * 2);
  return values;
}

/// Random-ish depth: smooth ramps, zero holes, large jumps; all values below 10000.
std::vector<uint16_t> MakeDepth(Rng* rng, int width, int height) {
  std::uniform_int_distribution<int> base(500, 9000), noise(-3, 3), event(0, 99), jump(0, 9999);
  std::vector<uint16_t> depth(size_t(width) * height);
  int value = base(*rng);
  for (size_t i = 0; i < depth.size(); ++i) {
    const int e = event(*rng);
    if (e < 3)
      value = jump(*rng);  // large jump anywhere in range
    else if (e < 6)
      value += 40 * noise(*rng);  // medium step (1-byte escape or absolute)
    else
      value += noise(*rng);  // small step (nibble)
    value = std::min(std::max(value, 0), 9999);
    depth[i] = (e >= 90 && e < 95) ? 0 : uint16_t(value);  // holes
  }
  for (int x = 0; x < width; ++x) depth[x] = 0;  // a zero row: long 0x66 runs
  return depth;
}

std::vector<uint8_t> MakeRgb(int width, int height, int shift) {
  std::vector<uint8_t> rgb(size_t(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* p = &rgb[(size_t(y) * width + x) * 3];
      p[0] = uint8_t(200 * x / width +
                     shift);  // smooth gradients: JPEG keeps them within a few levels
      p[1] = uint8_t(200 * y / height);
      p[2] = uint8_t(128 + shift);
    }
  }
  return rgb;
}

std::vector<OniFrame> MakeFrames(int width, int height, int count, bool with_color, uint64_t seed) {
  Rng rng(SeedFor(seed, "oni_test"));
  std::vector<OniFrame> frames(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    frames[i].depth_mm = MakeDepth(&rng, width, height);
    if (with_color) frames[i].rgb = MakeRgb(width, height, 10 * i);
  }
  return frames;
}

TEST(Oni16z, RoundTripsRandomArrays) {
  Rng rng(SeedFor(7, "16z"));
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + int(rng() % 3000);
    std::vector<uint16_t> values = MakeDepth(&rng, n, 1);
    std::vector<uint16_t> decoded;
    std::string what;
    const std::vector<uint8_t> z = oni::Encode16z(values.data(), values.size());
    ASSERT_TRUE(oni::Decode16z(z.data(), z.size(), values.size(), &decoded, &what)) << what;
    EXPECT_EQ(decoded, values);
    const std::vector<uint8_t> zt = oni::Encode16zT(values.data(), values.size(), 10000);
    ASSERT_TRUE(oni::Decode16zT(zt.data(), zt.size(), values.size(), &decoded, &what)) << what;
    EXPECT_EQ(decoded, values);
    // Asking for fewer values than the stream holds is refused, not overrun.
    if (n > 2) {
      EXPECT_FALSE(oni::Decode16zT(zt.data(), zt.size(), values.size() - 2, &decoded, &what));
    }
  }
}

TEST(Oni16z, EncoderMatchesOpenNI2RecorderPayloads) {
  ASSERT_TRUE(fs::is_regular_file(kReferenceOni)) << kReferenceOni << " (re-run cmake to unpack)";
  const std::vector<uint16_t> raw = ReadReferenceRaw();
  ASSERT_EQ(raw.size(), size_t(640 * 480 * 5));
  const std::string bytes = ReadBytes(kReferenceOni);
  const oni::Container container = oni::ParseContainer(bytes, kReferenceOni);
  const oni::ContainerNode* depth = container.FindNode(oni::NodeType::kDepth);
  ASSERT_NE(depth, nullptr);
  EXPECT_EQ(depth->codec, oni::kCodec16zT);
  ASSERT_EQ(depth->frames.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    const oni::FrameRecord& frame = depth->frames[i];
    const std::string recorded = bytes.substr(frame.payload_offset, frame.payload_size);
    const std::vector<uint8_t> ours = oni::Encode16zT(&raw[i * 640 * 480], 640 * 480, 10000);
    EXPECT_EQ(std::string(ours.begin(), ours.end()), recorded) << "frame " << i;
  }
}

TEST(OniRead, ReadsOpenNI2RecorderFileIdenticalToRawFrames) {
  ASSERT_TRUE(fs::is_regular_file(kReferenceOni)) << kReferenceOni << " (re-run cmake to unpack)";
  const std::vector<uint16_t> raw = ReadReferenceRaw();
  ASSERT_EQ(raw.size(), size_t(640 * 480 * 5));
  OniStreamInfo info;
  const std::vector<OniFrame> frames = ReadOni(kReferenceOni, &info);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(info.width, 640);
  EXPECT_EQ(info.height, 480);
  EXPECT_FALSE(info.has_color);
  EXPECT_EQ(info.depth_codec, DepthCodec::k16zT);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_TRUE(frames[i].rgb.empty());
    EXPECT_TRUE(std::equal(frames[i].depth_mm.begin(), frames[i].depth_mm.end(),
                           raw.begin() + i * 640 * 480))
        << "frame " << i;
  }
}

// ReadOni closes each recording's streams while OpenNI2's file player thread is held at its sleep
// (io/oni_player_hold.h): once per file, which also shows that the driver calls this executable's
// usleep (the link exports it). The reads run while busy threads oversubscribe the cores, the load
// under which closing crashed inside libOniFile before.
TEST(OniRead, ClosesEveryRecordingWhileThePlayerThreadIsHeld) {
  const std::vector<OniFrame> written = MakeFrames(160, 120, 3, true, 5);
  OniStreamInfo info;
  info.width = 160;
  info.height = 120;
  const std::string path = TempDir() + "/held.oni";
  WriteOni(path, info, written);
  std::atomic<bool> stop{false};
  std::vector<std::thread> busy;
  for (unsigned i = 0; i < 2 * std::max(1u, std::thread::hardware_concurrency()); ++i) {
    busy.emplace_back([&stop] {
      volatile uint64_t spin = 0;
      while (!stop.load()) spin = spin + 1;
    });
  }
  const int before = OniPlayerThreadsHeld();
  constexpr int kReads = 12;
  for (int i = 0; i < kReads; ++i) EXPECT_EQ(ReadOni(path).size(), 3u);
  stop.store(true);
  for (std::thread& thread : busy) thread.join();
  EXPECT_EQ(OniPlayerThreadsHeld() - before, kReads);
}

class OniRoundTrip : public ::testing::TestWithParam<DepthCodec> {};

TEST_P(OniRoundTrip, OpenNI2ReadsOurFilePixelExact) {
  const int width = 160, height = 120;
  const std::vector<OniFrame> written = MakeFrames(width, height, 4, true, 11);
  OniStreamInfo info;
  info.width = width;
  info.height = height;
  info.depth_codec = GetParam();
  const std::string path = TempDir() + "/roundtrip_" + std::to_string(int(GetParam())) + ".oni";
  WriteOni(path, info, written);

  OniStreamInfo read_info;
  const std::vector<OniFrame> read = ReadOni(path, &read_info);
  ASSERT_EQ(read.size(), written.size());
  EXPECT_EQ(read_info.width, width);
  EXPECT_EQ(read_info.height, height);
  EXPECT_EQ(read_info.fps, 30);
  EXPECT_TRUE(read_info.has_color);
  EXPECT_EQ(read_info.depth_codec, GetParam());
  EXPECT_NEAR(read_info.horizontal_fov_rad, info.horizontal_fov_rad, 1e-6);
  EXPECT_NEAR(read_info.vertical_fov_rad, info.vertical_fov_rad, 1e-6);
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].depth_mm, written[i].depth_mm) << "frame " << i;
    ASSERT_EQ(read[i].rgb.size(), written[i].rgb.size());
    double sum_abs = 0;
    int max_abs = 0;
    for (size_t k = 0; k < read[i].rgb.size(); ++k) {
      const int d = std::abs(int(read[i].rgb[k]) - int(written[i].rgb[k]));
      sum_abs += d;
      max_abs = std::max(max_abs, d);
    }
    EXPECT_LT(sum_abs / double(read[i].rgb.size()), 3.0) << "frame " << i;  // JPEG q90 on gradients
    EXPECT_LT(max_abs, 24) << "frame " << i;
  }
  fs::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Codecs, OniRoundTrip,
                         ::testing::Values(DepthCodec::kNone, DepthCodec::k16zT));

TEST(OniWrite, DeterministicBytesAndRecorderLayout) {
  const std::vector<OniFrame> frames = MakeFrames(64, 48, 3, true, 5);
  OniStreamInfo info;
  info.width = 64;
  info.height = 48;
  const std::string dir = TempDir();
  WriteOni(dir + "/a.oni", info, frames);
  WriteOni(dir + "/b.oni", info, frames);
  const std::string a = ReadBytes(dir + "/a.oni");
  EXPECT_EQ(a, ReadBytes(dir + "/b.oni"));
  EXPECT_FALSE(fs::exists(dir + "/a.oni.tmp." + std::to_string(::getpid())));

  const oni::Container container = oni::ParseContainer(a, "a.oni");
  EXPECT_TRUE(container.has_end_record);
  EXPECT_EQ(container.max_node_id, 2u);
  const oni::ContainerNode* depth = container.FindNode(oni::NodeType::kDepth);
  const oni::ContainerNode* image = container.FindNode(oni::NodeType::kImage);
  ASSERT_NE(depth, nullptr);
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(depth->frame_count, 3u);
  EXPECT_EQ(image->frame_count, 3u);
  EXPECT_EQ(image->codec, oni::kCodecJpeg);
  EXPECT_EQ(depth->max_timestamp_us, 66667u);
  for (const char* name : {"xnDeviceMaxDepth", "ZPD", "ShadowValue", "NoSampleValue", "ConstShift",
                           "ParamCoeff", "xnPixelFormat", "oniPixelFormat", "xnIsGenerating"}) {
    EXPECT_EQ(depth->int_properties.count(name), 1u) << name;
  }
  EXPECT_DOUBLE_EQ(depth->real_properties.at("ZPPS"), 0.1042);
  EXPECT_DOUBLE_EQ(depth->real_properties.at("LDDIS"), 7.5);
  for (const char* name : {"xnMapOutputMode", "xnCropping", "xnFOV", "xnSupportedMapOutputModes"}) {
    EXPECT_EQ(depth->general_properties.count(name), 1u) << name;
  }
  // The seek table (rewritten NodeAdded points at it) lists every NewData record.
  EXPECT_GT(depth->seek_table_offset, depth->frames.back().record_offset);
  const uint64_t entry1 = depth->seek_table_offset + 28 + 20 + 12;  // entry 1's position field
  uint64_t position = 0;
  std::memcpy(&position, a.data() + entry1, 8);
  EXPECT_EQ(position, depth->frames.front().record_offset);
  std::istringstream in(a);
  oni::ValidateDepthStream(container, in, "a.oni");
}

TEST(OniWrite, RefusesBadFramesNamingTheFile) {
  OniStreamInfo info;
  info.width = 8;
  info.height = 4;
  const std::string path = TempDir() + "/bad_write.oni";
  std::vector<OniFrame> frames(1);
  frames[0].depth_mm.assign(31, 100);
  try {
    WriteOni(path, info, frames);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(WriteOni(path, info, {}), Error);
  frames[0].depth_mm.assign(32, 10000);  // 16zT needs values below xnDeviceMaxDepth
  EXPECT_THROW(WriteOni(path, info, frames), Error);
  EXPECT_FALSE(fs::exists(path));
}

// OpenNI 1 through PCL: pcl::ONIGrabber (DeviceONI) reads ZPD/ZPPS/LDDIS/ShadowValue/NoSampleValue.
TEST(OniPcl, OniGrabberDeliversADepthFrame) {
  const int width = 640, height = 480;  // PCL's OpenNI 1 wrapper expects a Kinect mode
  // PCL's depth thread waits on a condition variable without a predicate, so a frame triggered
  // before that thread reaches its wait is lost (seen under load in CI): trigger again, up to
  // a frame per stream and attempt (depth and colour here), until one arrives.
  const int attempts = 12;
  std::vector<OniFrame> frames = MakeFrames(width, height, 2 * attempts, true, 3);
  OniStreamInfo info;
  const std::string path = TempDir() + "/grabber.oni";
  WriteOni(path, info, frames);
  std::atomic<int> received{0};
  std::atomic<int> valid_points{0};
  try {
    pcl::ONIGrabber grabber(path, /*repeat=*/false, /*stream=*/false);
    std::function<void(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr&)> callback =
        [&](const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud) {
          int valid = 0;
          for (const auto& p : cloud->points) valid += std::isfinite(p.z) ? 1 : 0;
          valid_points = valid;
          ++received;
        };
    grabber.registerCallback(callback);
    for (int attempt = 0; attempt < attempts && received == 0; ++attempt) {
      grabber.start();  // trigger mode: one frame per start(), delivered on PCL's threads
      for (int i = 0; i < 20 && received == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    grabber.stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let PCL's threads go idle
  } catch (const std::exception& e) {
    FAIL() << "pcl::ONIGrabber could not read " << path << ": " << e.what();
  }
  EXPECT_GT(received.load(), 0);
  EXPECT_GT(valid_points.load(), width * height / 2);
  fs::remove(path);
}

}  // namespace
}  // namespace cylhon
