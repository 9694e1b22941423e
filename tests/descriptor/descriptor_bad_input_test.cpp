// Bad input to the descriptor: empty candidates, NaN points and normals, missing normals, bad
// options. Each gives a clear cylhon::Error or a documented, counted skip — never a crash.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdio>

#include "core/config.h"
#include "descriptor/describe.h"
#include "descriptor/random_cloud.h"
#include "io/stores.h"

namespace cylhon {
namespace {

Candidate Human(uint64_t seed, int points) {
  const testing::Cloud cloud = testing::RandomCloud(seed, points);
  Candidate candidate;
  candidate.points_in_world = cloud.points_in_world;
  candidate.normals_in_world = cloud.normals_in_world;
  candidate.label = 1;
  candidate.frontal_deg = 45.0f;
  candidate.sample_id = "s001/" + std::to_string(seed);
  return candidate;
}

std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(DescriptorBadInput, EmptyCandidateIsSkippedAndCounted) {
  CandidateSet set;
  set.candidates.push_back(Candidate());  // no points at all
  set.candidates.push_back(Human(1, 300));
  DescribeStats stats;
  const DescriptorSet out = DescribeCandidates(set, DescriptorOptions(), {}, &stats);
  EXPECT_EQ(stats.skipped_too_few, 1);
  EXPECT_EQ(stats.described, 1);
  EXPECT_EQ(out.rows(), 5u);
  EXPECT_NE(stats.Summary().find("1 too few points"), std::string::npos) << stats.Summary();
  const DescriptorSet none = DescribeCandidates(CandidateSet(), DescriptorOptions());
  EXPECT_EQ(none.rows(), 0u);
  EXPECT_EQ(none.dimension, 2560);
}

TEST(DescriptorBadInput, NanPointsAndNormalsAreIgnoredAndCounted) {
  Candidate clean = Human(2, 400);
  Candidate dirty = clean;
  for (int i = 0; i < 50; ++i) {
    dirty.points_in_world.emplace_back(NAN, 0.0f, 1.0f);
    dirty.normals_in_world.emplace_back(0.0f, 0.0f, 1.0f);
    dirty.points_in_world.emplace_back(0.0f, 0.0f, 1.0f);
    dirty.normals_in_world.emplace_back(0.0f, INFINITY, 1.0f);
  }
  CandidateSet set;
  set.candidates = {clean, dirty};
  DescribeStats stats;
  const DescriptorSet out = DescribeCandidates(set, DescriptorOptions(), {}, &stats);
  EXPECT_EQ(stats.points_invalid, 100);
  ASSERT_EQ(out.rows(), 10u);
  // The NaNs change nothing (not even the cylinder's axis), and no NaN reaches the descriptor.
  for (size_t value = 0; value < 5u * out.dimension; ++value) {
    EXPECT_EQ(out.descriptors[value], out.descriptors[value + 5u * out.dimension]);
    EXPECT_TRUE(std::isfinite(out.descriptors[value]));
  }
  // All NaN: skipped, counted.
  Candidate all_nan;
  all_nan.points_in_world.assign(10, Eigen::Vector3f(NAN, NAN, NAN));
  all_nan.normals_in_world.assign(10, Eigen::Vector3f(NAN, NAN, NAN));
  set.candidates = {all_nan};
  const DescriptorSet skipped = DescribeCandidates(set, DescriptorOptions(), {}, &stats);
  EXPECT_EQ(skipped.rows(), 0u);
  EXPECT_EQ(stats.skipped_too_few, 1);
}

TEST(DescriptorBadInput, CandidateEntirelyOutsideTheCylinderIsSkipped) {
  Candidate high = Human(3, 100);
  for (auto& point : high.points_in_world) point.z() += 5.0f;  // above the 2 m top
  CandidateSet set;
  set.candidates = {high};
  DescribeStats stats;
  EXPECT_EQ(DescribeCandidates(set, DescriptorOptions(), {}, &stats).rows(), 0u);
  EXPECT_EQ(stats.points_outside, 100);
  EXPECT_EQ(stats.skipped_too_few, 1);
}

TEST(DescriptorBadInput, MissingNormalsAreAClearError) {
  CandidateSet set;
  set.candidates.push_back(Human(4, 100));
  set.candidates[0].normals_in_world.clear();
  const std::string error =
      ErrorOf([&] { DescribeCandidates(set, DescriptorOptions(), {}, nullptr, "in.h5"); });
  EXPECT_NE(error.find("in.h5"), std::string::npos) << error;
  EXPECT_NE(error.find("normals"), std::string::npos) << error;
  EXPECT_NE(error.find("s001/4"), std::string::npos) << error;
}

TEST(DescriptorBadInput, StoreWithoutNormalsIsAClearError) {
  const std::string path = "descriptor_bad_input_no_normals.h5";
  CandidateSet set;
  set.candidates.push_back(Human(5, 50));
  WriteCandidates(path, set);
  {  // remove /normals, as a store written by another tool might lack it
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    ASSERT_GE(H5Ldelete(file, "normals", H5P_DEFAULT), 0);
    H5Fclose(file);
  }
  const std::string error =
      ErrorOf([&] { DescribeCandidates(ReadCandidates(path), DescriptorOptions()); });
  EXPECT_NE(error.find("normals"), std::string::npos) << error;
  std::remove(path.c_str());
}

TEST(DescriptorBadInput, BadOptionsAreRefusedWithTheKey) {
  DescriptorOptions options;
  options.radial_cuts = 0;
  std::string error = ErrorOf([&] { DescribeCandidates(CandidateSet(), options); });
  EXPECT_NE(error.find("radial_cuts"), std::string::npos) << error;
  options = DescriptorOptions();
  options.radius_m = NAN;
  error = ErrorOf([&] { DescribeCandidates(CandidateSet(), options); });
  EXPECT_NE(error.find("radius_m"), std::string::npos) << error;

  Schema schema;
  schema.Add(DescriptorOptionsBinding().spec());
  error = ErrorOf(
      [&] { Config::FromText("[descriptor]\npolyhedron = sphere\n", "bad.ini").Validate(schema); });
  EXPECT_NE(error.find("polyhedron"), std::string::npos) << error;
  EXPECT_NE(error.find("octahedron"), std::string::npos) << error;
  error = ErrorOf(
      [&] { Config::FromText("[descriptor]\nhypotheses = 0\n", "bad.ini").Validate(schema); });
  EXPECT_NE(error.find("hypotheses"), std::string::npos) << error;
}

}  // namespace
}  // namespace cylhon
