// io/xz_file.h: what `xz` compressed comes back byte for byte; damaged or foreign files are refused
// naming the file.
#include "io/xz_file.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>

#include "core/error.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string Compressed(const testing::TempDir& dir, const std::string& name,
                       const std::string& bytes) {
  WriteBytes(dir.File(name), bytes);
  EXPECT_EQ(std::system(("xz -6 --threads=1 " + dir.File(name)).c_str()), 0);
  return dir.File(name + ".xz");
}

std::string ExpectRefused(const std::string& path) {
  try {
    ReadXzFile(path);
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()).rfind(path + ": ", 0), 0u) << error.what();
    return error.what();
  }
  ADD_FAILURE() << path << " was read";
  return "";
}

TEST(XzFile, RoundTripsWhatXzCompressed) {
  testing::TempDir dir("xz_round_trip");
  std::mt19937 rng(7);
  for (size_t size : {size_t{0}, size_t{1}, size_t{1000}, size_t{300000}}) {
    std::string bytes(size, '\0');
    for (char& byte : bytes) byte = static_cast<char>("0123456789 :.\n"[rng() % 14]);
    const std::string path = Compressed(dir, "f" + std::to_string(size), bytes);
    EXPECT_TRUE(IsXzPath(path));
    EXPECT_EQ(ReadXzFile(path), bytes) << size;
  }
  EXPECT_FALSE(IsXzPath(dir.File("model.svm")));
  EXPECT_FALSE(IsXzPath(".xz"));
}

TEST(XzFile, RefusesDamagedAndForeignFilesNamingThem) {
  testing::TempDir dir("xz_refused");
  std::string bytes;
  for (int i = 0; i < 20000; ++i) bytes += std::to_string(i) + ":0.5 ";
  const std::string good = Compressed(dir, "good", bytes);
  const std::string compressed = testing::ReadBytes(good);

  const std::string truncated = dir.File("truncated.xz");
  WriteBytes(truncated, compressed.substr(0, compressed.size() / 2));
  EXPECT_NE(ExpectRefused(truncated).find("truncated"), std::string::npos);

  std::string flipped = compressed;
  flipped[flipped.size() / 2] ^= 0x55;
  const std::string corrupt = dir.File("corrupt.xz");
  WriteBytes(corrupt, flipped);
  ExpectRefused(corrupt);

  const std::string plain = dir.File("plain.xz");
  WriteBytes(plain, "svm_type c_svc\n");
  EXPECT_NE(ExpectRefused(plain).find("not xz data"), std::string::npos);
  ExpectRefused(dir.File("absent.xz"));
  try {
    ReadXzFile(good, 100);
    ADD_FAILURE() << "no size limit";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("more than 100 bytes"), std::string::npos);
  }
}

}  // namespace
}  // namespace cylhon
