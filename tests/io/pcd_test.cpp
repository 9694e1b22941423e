// Organized PCD: our writer is read back by PCL exactly, bytes are deterministic, and the real
// Kinect frame five_people.pcd (640x480, binary_compressed) reads through ReadOrganizedPcd.
#include "io/pcd.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

std::string TempDir() { return testing::ProgramTempDir("pcd_test"); }

using testing::ReadBytes;

OrganizedCloud MakeCloud(int width, int height, bool with_rgb, uint64_t seed) {
  Rng rng(SeedFor(seed, "pcd_test"));
  std::uniform_real_distribution<float> coordinate(-2.0f, 2.0f), depth(0.5f, 4.0f);
  std::uniform_int_distribution<int> byte(0, 255), hole(0, 9);
  OrganizedCloud cloud;
  cloud.width = width;
  cloud.height = height;
  for (int i = 0; i < width * height; ++i) {
    cloud.points_in_camera.push_back(
        hole(rng) == 0 ? Eigen::Vector3f::Constant(NAN)
                       : Eigen::Vector3f(coordinate(rng), coordinate(rng), depth(rng)));
    if (with_rgb) {
      for (int c = 0; c < 3; ++c) cloud.rgb.push_back(uint8_t(byte(rng)));
    }
  }
  return cloud;
}

void ExpectSameCloud(const OrganizedCloud& a, const OrganizedCloud& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.points_in_camera.size(), b.points_in_camera.size());
  for (size_t i = 0; i < a.points_in_camera.size(); ++i) {
    const Eigen::Vector3f& p = a.points_in_camera[i];
    const Eigen::Vector3f& q = b.points_in_camera[i];
    if (!p.allFinite()) {
      EXPECT_TRUE(q.array().isNaN().all()) << i;
    } else {
      EXPECT_EQ(p, q) << i;  // binary float32: bit-exact
    }
  }
}

TEST(Pcd, RoundTripsWithAndWithoutColour) {
  for (bool with_rgb : {true, false}) {
    const OrganizedCloud cloud = MakeCloud(40, 30, with_rgb, with_rgb ? 1 : 2);
    const std::string path = TempDir() + "/roundtrip.pcd";
    WriteOrganizedPcd(path, cloud);
    const OrganizedCloud read = ReadOrganizedPcd(path);
    ExpectSameCloud(cloud, read);
    ASSERT_EQ(read.rgb.size(), cloud.size() * 3);  // the file always has rgba
    for (size_t k = 0; k < read.rgb.size(); ++k) {
      EXPECT_EQ(read.rgb[k], with_rgb ? cloud.rgb[k] : 0) << k;
    }
  }
}

TEST(Pcd, PclReadsOurFileAsXyzrgba) {
  const OrganizedCloud cloud = MakeCloud(16, 12, true, 3);
  const std::string path = TempDir() + "/pcl.pcd";
  WriteOrganizedPcd(path, cloud);
  pcl::PointCloud<pcl::PointXYZRGBA> points;
  ASSERT_EQ(pcl::io::loadPCDFile(path, points), 0);
  EXPECT_EQ(points.width, 16u);
  EXPECT_EQ(points.height, 12u);
  EXPECT_TRUE(points.isOrganized());
  for (size_t i = 0; i < points.size(); ++i) {
    if (cloud.points_in_camera[i].allFinite()) {
      EXPECT_EQ(points[i].z, cloud.points_in_camera[i].z());
    } else {
      EXPECT_TRUE(std::isnan(points[i].z));
    }
    EXPECT_EQ(points[i].r, cloud.rgb[3 * i]);
    EXPECT_EQ(points[i].g, cloud.rgb[3 * i + 1]);
    EXPECT_EQ(points[i].b, cloud.rgb[3 * i + 2]);
    EXPECT_EQ(points[i].a, 255);
  }
}

TEST(Pcd, DeterministicBytesAndAtomic) {
  const OrganizedCloud cloud = MakeCloud(20, 10, true, 4);
  const std::string dir = TempDir();
  WriteOrganizedPcd(dir + "/a.pcd", cloud);
  WriteOrganizedPcd(dir + "/b.pcd", cloud);
  EXPECT_EQ(ReadBytes(dir + "/a.pcd"), ReadBytes(dir + "/b.pcd"));
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
  OrganizedCloud bad = cloud;
  bad.points_in_camera.pop_back();
  EXPECT_THROW(WriteOrganizedPcd(dir + "/bad.pcd", bad), Error);
  EXPECT_FALSE(fs::exists(dir + "/bad.pcd"));
}

TEST(Pcd, ReadsRealKinectFrameFivePeople) {
  const std::string path = std::string(CYLHON_DATA_DIR) + "/pcl/five_people.pcd";
  ASSERT_TRUE(fs::is_regular_file(path)) << path << " (vendored in the repository)";
  const OrganizedCloud cloud = ReadOrganizedPcd(path);
  EXPECT_EQ(cloud.width, 640);
  EXPECT_EQ(cloud.height, 480);
  ASSERT_EQ(cloud.rgb.size(), size_t(640 * 480 * 3));
  size_t finite = 0;
  double sum_z = 0;
  for (const Eigen::Vector3f& p : cloud.points_in_camera) {
    if (p.allFinite()) {
      ++finite;
      sum_z += p.z();
    }
  }
  EXPECT_GT(finite, cloud.size() / 2);  // a Kinect frame: most pixels have depth
  const double mean_z = sum_z / double(finite);
  EXPECT_GT(mean_z, 0.5);  // metres, in the Kinect's range
  EXPECT_LT(mean_z, 10.0);
  // Writing it back with our writer and reading again gives the same cloud.
  const std::string copy = TempDir() + "/five_people_copy.pcd";
  WriteOrganizedPcd(copy, cloud);
  const OrganizedCloud again = ReadOrganizedPcd(copy);
  ExpectSameCloud(cloud, again);
  EXPECT_EQ(again.rgb, cloud.rgb);
}

}  // namespace
}  // namespace cylhon
