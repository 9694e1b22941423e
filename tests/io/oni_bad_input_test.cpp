// ReadOni refuses bad files with a cylhon::Error naming the file (never an OpenNI crash): missing
// file, wrong magic, truncation at every record boundary and inside records, wrong frame size, zero
// frames, no depth stream, corrupt 16zT payload, bad record magic. The inputs are made here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "io/oni.h"
#include "io/oni_container.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 32, kHeight = 24;

std::string TempDir() { return testing::ProgramTempDir("oni_bad_input"); }

using testing::ReadBytes;

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

/// ReadOni(path) must throw cylhon::Error whose message names the file (and contains `expect`).
void ExpectRefused(const std::string& path, const std::string& expect = "") {
  try {
    ReadOni(path);
    ADD_FAILURE() << "ReadOni accepted " << path;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(expect), std::string::npos)
        << "expected '" << expect << "' in: " << message;
  }
}

std::vector<OniFrame> Frames(int count) {
  std::vector<OniFrame> frames(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    frames[i].depth_mm.resize(kWidth * kHeight);
    frames[i].rgb.resize(kWidth * kHeight * 3);
    for (int k = 0; k < kWidth * kHeight; ++k)
      frames[i].depth_mm[k] = uint16_t(k % 7 == 0 ? 0 : 800 + (13 * k) % 5000 + i);
    for (size_t k = 0; k < frames[i].rgb.size(); ++k) frames[i].rgb[k] = uint8_t(k + i);
  }
  return frames;
}

std::string GoodFile(const std::string& name) {
  OniStreamInfo info;
  info.width = kWidth;
  info.height = kHeight;
  const std::string path = TempDir() + "/" + name;
  WriteOni(path, info, Frames(3));
  return path;
}

/// What to break in a hand-made container.
struct Craft {
  bool depth_node = true;
  int frames = 2;
  size_t depth_values = kWidth * kHeight;  // values per depth frame
  bool corrupt_table = false;              // a 16zT index beyond the table
};

/// A minimal container written with ContainerWriter, with the properties OpenNI2 needs.
std::string Crafted(const std::string& name, const Craft& craft) {
  std::ostringstream out;
  oni::ContainerWriter writer(out);
  const uint32_t mode[3] = {uint32_t(kWidth), uint32_t(kHeight), 30};
  const char cropping[12] = {};
  const uint32_t node = craft.depth_node
                            ? writer.AddNode("Depth", oni::NodeType::kDepth, oni::kCodec16zT)
                            : writer.AddNode("Image", oni::NodeType::kImage, oni::kCodecNone);
  writer.AddInt(node, "xnDeviceMaxDepth", 10000);
  writer.AddGeneral(node, "xnMapOutputMode", mode, sizeof(mode));
  writer.AddInt(node, "oniPixelFormat", craft.depth_node ? 100 : 200);
  writer.AddGeneral(node, "xnCropping", cropping, sizeof(cropping));
  writer.BeginData();
  std::vector<uint16_t> depth(craft.depth_values);
  for (size_t k = 0; k < depth.size(); ++k) depth[k] = uint16_t(1000 + k % 50);
  for (int i = 0; i < craft.frames; ++i) {
    std::vector<uint8_t> payload = oni::Encode16zT(depth.data(), depth.size(), 10000);
    if (craft.corrupt_table) payload[0] = 1;  // table of 1 value: later indices are out of range
    writer.AddFrame(node, uint64_t(i) * 33333, payload.data(), payload.size());
  }
  writer.Finish();
  const std::string path = TempDir() + "/" + name;
  WriteBytes(path, out.str());
  return path;
}

/// Offsets where a record starts (plus the end of the file).
std::vector<size_t> RecordBoundaries(const std::string& bytes) {
  std::vector<size_t> boundaries;
  size_t pos = oni::kFileHeaderSize;
  while (pos + oni::kRecordHeaderSize <= bytes.size()) {
    boundaries.push_back(pos);
    uint32_t type, fields, payload;
    std::memcpy(&type, bytes.data() + pos + 4, 4);
    std::memcpy(&fields, bytes.data() + pos + 12, 4);
    std::memcpy(&payload, bytes.data() + pos + 16, 4);
    pos += size_t(fields) + payload;
    if (type == uint32_t(oni::RecordType::kEnd)) break;
  }
  boundaries.push_back(pos);
  return boundaries;
}

TEST(OniBadInput, CraftedGoodFileIsAccepted) {  // the crafting helper itself makes valid files
  const std::vector<OniFrame> frames = ReadOni(Crafted("crafted_good.oni", Craft()));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].depth_mm[51], 1001);
}

TEST(OniBadInput, MissingFile) { ExpectRefused(TempDir() + "/does_not_exist.oni", "cannot open"); }

TEST(OniBadInput, WrongMagic) {
  const std::string path = GoodFile("wrong_magic.oni");
  std::string bytes = ReadBytes(path);
  bytes.replace(0, 4, "PK\x03\x04");
  WriteBytes(path, bytes);
  ExpectRefused(path, "magic");
  WriteBytes(path, "hello, not an ONI file at all, but long enough");
  ExpectRefused(path, "magic");
  WriteBytes(path, "");
  ExpectRefused(path, "not an ONI file");
}

TEST(OniBadInput, TruncatedAtEveryRecordBoundaryAndInside) {
  const std::string good = GoodFile("truncated_source.oni");
  const std::string bytes = ReadBytes(good);
  const std::vector<size_t> boundaries = RecordBoundaries(bytes);
  ASSERT_GT(boundaries.size(), 20u);
  ASSERT_EQ(boundaries.back(), bytes.size());
  std::vector<size_t> cuts = {0, 3, 10, 23};
  for (size_t i = 0; i + 1 < boundaries.size(); ++i) {
    const size_t start = boundaries[i], next = boundaries[i + 1];
    for (size_t cut : {start, start + 1, start + 27, (start + next) / 2, next - 1}) {
      if (cut < bytes.size()) cuts.push_back(cut);
    }
  }
  const std::string path = TempDir() + "/truncated.oni";
  for (size_t cut : cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(bytes.size()));
    WriteBytes(path, bytes.substr(0, cut));
    ExpectRefused(path);
  }
  EXPECT_EQ(ReadOni(good).size(), 3u);  // the untouched file is fine
}

TEST(OniBadInput, BadRecordMagicInTheMiddle) {
  const std::string path = GoodFile("bad_record_magic.oni");
  std::string bytes = ReadBytes(path);
  const std::vector<size_t> boundaries = RecordBoundaries(bytes);
  bytes[boundaries[5]] = 'X';
  WriteBytes(path, bytes);
  ExpectRefused(path, "record magic");
}

TEST(OniBadInput, FrameOfWrongSize) {
  Craft craft;
  craft.depth_values = kWidth * kHeight - 5;
  ExpectRefused(Crafted("wrong_size_small.oni", craft), "wrong size");
  craft.depth_values = kWidth * kHeight + 1;
  ExpectRefused(Crafted("wrong_size_large.oni", craft), "frame 1");
}

TEST(OniBadInput, CutColourFrame) {
  const std::string path = GoodFile("cut_colour.oni");
  std::string bytes = ReadBytes(path);
  const oni::Container container = oni::ParseContainer(bytes, path);
  const oni::FrameRecord& frame = container.FindNode(oni::NodeType::kImage)->frames[1];
  bytes[frame.payload_offset + frame.payload_size - 1] = 0;  // EOI marker gone
  WriteBytes(path, bytes);
  ExpectRefused(path, "colour frame 2");
}

TEST(OniBadInput, CorruptDepthPayload) {
  Craft craft;
  craft.corrupt_table = true;
  ExpectRefused(Crafted("corrupt_table.oni", craft), "corrupt");
}

TEST(OniBadInput, ZeroFrames) {
  Craft craft;
  craft.frames = 0;
  ExpectRefused(Crafted("zero_frames.oni", craft), "zero frames");
}

TEST(OniBadInput, NoDepthStream) {
  Craft craft;
  craft.depth_node = false;
  ExpectRefused(Crafted("no_depth.oni", craft), "no depth stream");
}

TEST(OniBadInput, RandomByteMutationsAreRefusedOrAcceptedCleanly) {
  // Our parser + validator (what guards OpenNI2) only ever throws cylhon::Error on mutated files.
  const std::string bytes = ReadBytes(GoodFile("mutation_source.oni"));
  uint64_t state = 12345;
  auto next = [&state]() {  // splitmix64: deterministic
    state += 0x9E3779B97F4A7C15ull;
    uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  int refused = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string mutated = bytes;
    const int flips = 1 + int(next() % 4);
    for (int f = 0; f < flips; ++f) {
      // Mostly in the first 2 KB (headers and properties), sometimes anywhere.
      const size_t limit = (next() % 4 == 0) ? mutated.size() : std::min<size_t>(2048, mutated.size());
      mutated[next() % limit] = char(next() & 0xFF);
    }
    try {
      const oni::Container container = oni::ParseContainer(mutated, "mutated.oni");
      std::istringstream in(mutated);
      oni::ValidateDepthStream(container, in, "mutated.oni");
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("mutated.oni"), std::string::npos) << e.what();
      ++refused;
    }
  }
  EXPECT_GT(refused, 0);
}

TEST(OniBadInput, Decoders16zNeverOverrun) {  // every prefix of a payload decodes or fails cleanly
  std::vector<uint16_t> values(300);
  for (size_t k = 0; k < values.size(); ++k) values[k] = uint16_t((k * 7919) % 9000);
  const std::vector<uint8_t> zt = oni::Encode16zT(values.data(), values.size(), 10000);
  std::vector<uint16_t> out;
  std::string what;
  for (size_t n = 0; n < zt.size(); ++n) {
    const bool ok = oni::Decode16zT(zt.data(), n, values.size(), &out, &what);
    EXPECT_TRUE(!ok || out.size() < values.size()) << n;
  }
  EXPECT_TRUE(oni::Decode16zT(zt.data(), zt.size(), values.size(), &out, &what)) << what;
  EXPECT_EQ(out, values);
}

}  // namespace
}  // namespace cylhon
