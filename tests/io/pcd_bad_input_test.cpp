// ReadOrganizedPcd refuses bad files with a cylhon::Error naming the file: missing, garbage, empty,
// missing x/y/z fields, unorganized (height 1), NaN-only, truncated binary data. Inputs made here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/pcd.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("cylhon_pcd_bad_input_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  static const struct Cleanup {  // removed when the test program exits
    fs::path path;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  } cleanup{dir};
  return (dir / name).string();
}

std::string WriteFile(const std::string& name, const std::string& bytes) {
  const std::string path = TempPath(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  return path;
}

std::string AsciiPcd(const std::string& fields, const std::string& types, int width, int height,
                     const std::string& rows) {
  std::string sizes, counts;
  for (size_t i = 0, n = 0; i <= fields.size(); ++i) {
    if (i == fields.size() || fields[i] == ' ') {
      sizes += (n++ ? " 4" : "4");
      counts += (n > 1 ? " 1" : "1");
    }
  }
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " +
         counts + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(width * height) + "\nDATA ascii\n" +
         rows;
}

void ExpectRefused(const std::string& path, const std::string& expect,
                   const PcdReadOptions& options = {}) {
  try {
    ReadOrganizedPcd(path, options);
    ADD_FAILURE() << "ReadOrganizedPcd accepted " << path;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(expect), std::string::npos)
        << "expected '" << expect << "' in: " << message;
  }
}

TEST(PcdBadInput, AsciiHelperMakesAValidFile) {
  const std::string path = WriteFile(
      "valid.pcd", AsciiPcd("x y z", "F F F", 2, 2, "0 0 1\n1 0 1\n0 1 1\nnan nan nan\n"));
  const OrganizedCloud cloud = ReadOrganizedPcd(path);
  EXPECT_EQ(cloud.width, 2);
  EXPECT_EQ(cloud.height, 2);
  EXPECT_TRUE(cloud.rgb.empty());
  EXPECT_FLOAT_EQ(cloud.points_in_camera[1].x(), 1.0f);
  EXPECT_TRUE(std::isnan(cloud.points_in_camera[3].z()));
}

TEST(PcdBadInput, MissingFile) { ExpectRefused(TempPath("does_not_exist.pcd"), "missing"); }

TEST(PcdBadInput, Garbage) {
  ExpectRefused(WriteFile("garbage.pcd", "this is not a point cloud\n\x01\x02\x03 at all\n"),
                "not a PCD");
  std::string random_bytes;
  for (int i = 0; i < 2000; ++i) random_bytes.push_back(char((i * 7919 + 13) % 256));
  ExpectRefused(WriteFile("random.pcd", random_bytes), "");
}

TEST(PcdBadInput, EmptyFileAndEmptyCloud) {
  ExpectRefused(WriteFile("empty.pcd", ""), "empty");
  ExpectRefused(WriteFile("zero_points.pcd", AsciiPcd("x y z", "F F F", 0, 0, "")), "");
}

TEST(PcdBadInput, MissingXyzFields) {
  ExpectRefused(WriteFile("no_z.pcd", AsciiPcd("x y", "F F", 2, 2, "0 0\n1 0\n0 1\n1 1\n")),
                "missing x/y/z");
  ExpectRefused(WriteFile("intensity.pcd", AsciiPcd("intensity", "F", 2, 2, "1\n2\n3\n4\n")),
                "missing x/y/z");
}

TEST(PcdBadInput, UnorganizedWhenOrganizedRequired) {
  const std::string path =
      WriteFile("unorganized.pcd", AsciiPcd("x y z", "F F F", 3, 1, "0 0 1\n1 0 1\n0 1 1\n"));
  ExpectRefused(path, "unorganized");
  PcdReadOptions options;
  options.require_organized = false;
  EXPECT_EQ(ReadOrganizedPcd(path, options).width, 3);
}

TEST(PcdBadInput, NanOnly) {
  const std::string path = WriteFile(
      "nan_only.pcd",
      AsciiPcd("x y z", "F F F", 2, 2, "nan nan nan\nnan nan nan\nnan nan nan\nnan nan nan\n"));
  ExpectRefused(path, "NaN");
  PcdReadOptions options;
  options.allow_all_nan = true;
  EXPECT_EQ(ReadOrganizedPcd(path, options).size(), 4u);
}

TEST(PcdBadInput, TruncatedBinaryData) {
  OrganizedCloud cloud;
  cloud.width = 8;
  cloud.height = 6;
  cloud.points_in_camera.assign(48, Eigen::Vector3f(0.1f, 0.2f, 1.5f));
  const std::string good = TempPath("truncated_source.pcd");
  WriteOrganizedPcd(good, cloud);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ExpectRefused(WriteFile("truncated.pcd", bytes.substr(0, bytes.size() - 100)), "");
}

}  // namespace
}  // namespace cylhon
