// Writes the binary seeds of tests/fuzz/corpus/ with our own writers (run by hand, not by ctest):
//   g++ -std=c++17 -Isrc -I/usr/include/eigen3 tests/fuzz/make_seed_corpus.cpp \
//     build-fuzz/libcylhon_io.a build-fuzz/libcylhon_core.a -lOpenNI2 $(pkg-config --libs opencv4) \
//     -lpcl_io -lpcl_common ... && ./a.out tests/fuzz/corpus
// Small on purpose: 16x12 depth frames, 4x3 clouds, 1-3 Kinects.
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/calibration_file.h"
#include "io/oni.h"
#include "io/oni_container.h"
#include "io/pcd.h"

namespace {

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "tests/fuzz/corpus";
  // ONI: 16zT and NONE codecs, 2 frames; plus a copy truncated mid-way through the last frame.
  for (const auto codec : {cylhon::DepthCodec::k16zT, cylhon::DepthCodec::kNone}) {
    cylhon::OniStreamInfo info;
    info.width = 16;
    info.height = 12;
    info.has_color = false;
    info.depth_codec = codec;
    std::vector<cylhon::OniFrame> frames(2);
    for (size_t f = 0; f < frames.size(); ++f) {
      frames[f].timestamp_us = 33333 * f;
      for (int i = 0; i < info.width * info.height; ++i)
        frames[f].depth_mm.push_back(uint16_t(i % 7 == 0 ? 0 : 1000 + 37 * (i % 13) + 200 * f));
    }
    const std::string name = codec == cylhon::DepthCodec::k16zT ? "16zT" : "none";
    const std::string path = dir + "/oni_container/" + name + ".oni";
    cylhon::WriteOni(path, info, frames);
    const std::string bytes = ReadBytes(path);
    WriteBytes(dir + "/oni_container/" + name + "_truncated.oni", bytes.substr(0, bytes.size() - 40));
    // 16z payloads for the decoder target: first byte = output bound / 64.
    std::vector<uint16_t> values(frames[0].depth_mm);
    const std::vector<uint8_t> z = cylhon::oni::Encode16z(values.data(), values.size());
    const std::vector<uint8_t> zt = cylhon::oni::Encode16zT(values.data(), values.size(), 10000);
    if (codec == cylhon::DepthCodec::k16zT) {
      WriteBytes(dir + "/decode_16z/16z.bin", std::string(1, '\x04') + std::string(z.begin(), z.end()));
      WriteBytes(dir + "/decode_16z/16zT.bin",
                 std::string(1, '\x04') + std::string(zt.begin(), zt.end()));
    }
  }
  // PCD: a 4x3 organized cloud with a few NaNs, and a 12x1 unorganized one.
  for (const auto& [name, width, height] :
       std::vector<std::tuple<std::string, int, int>>{{"organized", 4, 3}, {"unorganized", 12, 1}}) {
    cylhon::OrganizedCloud cloud;
    cloud.width = width;
    cloud.height = height;
    for (int i = 0; i < width * height; ++i) {
      cloud.points_in_camera.emplace_back(0.1f * i, -0.05f * i, i % 5 == 0 ? NAN : 1.5f + 0.01f * i);
      cloud.rgb.insert(cloud.rgb.end(), {uint8_t(i), uint8_t(2 * i), uint8_t(3 * i)});
    }
    cylhon::WriteOrganizedPcd(dir + "/pcd_header/" + name + ".pcd", cloud);
  }
  // Calibration: 3 Kinects (the paper's platform) and 1.
  for (int count : {3, 1}) {
    cylhon::Calibration calibration;
    calibration.provenance = "fuzz seed";
    for (int k = 0; k < count; ++k) {
      cylhon::KinectCalibration kinect;
      kinect.world_from_kinect =
          cylhon::Rigid3::FromAxisAngle(Eigen::Vector3d::UnitZ(), 2.0944 * k, Eigen::Vector3d(2.7, 0, 2));
      calibration.kinects.push_back(kinect);
    }
    cylhon::WriteCalibration(dir + "/calibration/kinects" + std::to_string(count) + ".yml", calibration);
  }
  return 0;
}
