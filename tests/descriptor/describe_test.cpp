#include "descriptor/describe.h"

#include <gtest/gtest.h>

#include <cmath>

#include "descriptor/random_cloud.h"

namespace cylhon {
namespace {

Candidate MakeCandidate(uint64_t seed, int label, int view, float frontal_deg) {
  const testing::Cloud cloud = testing::RandomCloud(seed, 500);
  Candidate candidate;
  candidate.points_in_world = cloud.points_in_world;
  candidate.normals_in_world = cloud.normals_in_world;
  candidate.label = label;
  candidate.view = view;
  candidate.frontal_deg = frontal_deg;
  candidate.sample_id = "s00" + std::to_string(seed) + "/0001";
  candidate.subject = label == 1 ? "person" + std::to_string(seed) : "";
  return candidate;
}

CandidateSet ThreeCandidates() {
  CandidateSet set;
  set.candidates.push_back(MakeCandidate(1, 1, -1, 30.0f));  // human CPC
  set.candidates.push_back(MakeCandidate(2, 0, -1, NAN));    // object CPC
  set.candidates.push_back(MakeCandidate(3, 1, 2, 30.0f));   // human seen by Kinect 2 only
  return set;
}

TEST(Describe, OneRowPerHypothesisPlusTheTrueFrontForHumans) {
  DescriptorOptions options;
  DescribeStats stats;
  const DescriptorSet out = DescribeCandidates(ThreeCandidates(), options, {}, &stats);
  ASSERT_EQ(out.dimension, 2560);
  ASSERT_EQ(out.rows(), 4u + 1u + 4u);  // CPC only by default: human 4 + 1, object 4
  EXPECT_EQ(out.descriptors.size(), out.rows() * 2560);
  EXPECT_EQ(stats.described, 2);
  EXPECT_EQ(stats.skipped_view, 1);
  EXPECT_EQ(stats.rows, 9);
  const std::vector<float> expected_deg = {0, 90, 180, 270, 30, 0, 90, 180, 270};
  for (size_t row = 0; row < out.rows(); ++row) {
    EXPECT_EQ(out.hypothesis_deg[row], expected_deg[row]);
    EXPECT_EQ(out.true_front[row], row == 4 ? 1 : 0);
    EXPECT_EQ(out.candidate[row], row < 5 ? 0 : 1);
    EXPECT_EQ(out.label[row], row < 5 ? 1 : 0);
    EXPECT_EQ(out.view[row], -1);
    if (row < 5) {
      EXPECT_EQ(out.frontal_deg[row], 30.0f);
    } else {
      EXPECT_TRUE(std::isnan(out.frontal_deg[row]));
    }
  }
  // Each row is exactly the fast descriptor of its candidate and hypothesis.
  const CylHon describer(options);
  const CandidateSet input = ThreeCandidates();
  const Candidate& human = input.candidates[0];
  const std::vector<float> true_front =
      describer.Describe(describer.Prepare(human.points_in_world, human.normals_in_world), 30.0);
  EXPECT_TRUE(std::equal(true_front.begin(), true_front.end(), out.Row(4)));
  EXPECT_EQ(out.attributes.at("dimension"), "2560");
  EXPECT_EQ(out.attributes.at("descriptor.polyhedron"), "octahedron");
  EXPECT_NE(out.attributes.at("block_order").find("radial"), std::string::npos);
}

TEST(Describe, ViewsOptionSelectsCandidates) {
  DescriptorOptions options;
  options.true_front_rows = false;
  options.hypotheses = 2;
  options.views = DescribeViews::kSingle;
  DescriptorSet out = DescribeCandidates(ThreeCandidates(), options);
  ASSERT_EQ(out.rows(), 2u);
  EXPECT_EQ(out.view[0], 2);
  options.views = DescribeViews::kAll;
  out = DescribeCandidates(ThreeCandidates(), options);
  EXPECT_EQ(out.rows(), 6u);
  EXPECT_EQ(out.hypothesis_deg[1], 180.0f);
}

TEST(Describe, ShardsPartitionTheRows) {
  DescriptorOptions options;
  options.views = DescribeViews::kAll;
  const DescriptorSet whole = DescribeCandidates(ThreeCandidates(), options);
  size_t rows = 0;
  for (int shard = 0; shard < 2; ++shard) {
    DescribeStats stats;
    const DescriptorSet part = DescribeCandidates(
        ThreeCandidates(), options, [shard](size_t i) { return int(i % 2) == shard; }, &stats);
    for (size_t row = 0; row < part.rows(); ++row) {
      EXPECT_EQ(int(part.candidate[row] % 2), shard);
      // The same bytes as the whole run's row for that candidate and hypothesis.
      for (size_t whole_row = 0; whole_row < whole.rows(); ++whole_row) {
        if (whole.candidate[whole_row] == part.candidate[row] &&
            whole.hypothesis_deg[whole_row] == part.hypothesis_deg[row] &&
            whole.true_front[whole_row] == part.true_front[row]) {
          EXPECT_TRUE(
              std::equal(part.Row(row), part.Row(row) + part.dimension, whole.Row(whole_row)));
        }
      }
    }
    rows += part.rows();
    EXPECT_GT(stats.skipped_shard, 0);
  }
  EXPECT_EQ(rows, whole.rows());
}

TEST(Describe, OptionsRoundTripThroughTheIniBinding) {
  const auto& binding = DescriptorOptionsBinding();
  DescriptorOptions options;
  options.radius_m = 0.4;
  options.polyhedron = PolyhedronKind::kIcosahedron;
  options.views = DescribeViews::kAll;
  options.klaser_threshold = true;
  const DescriptorOptions parsed =
      binding.Parse(Config::FromText("[descriptor]\n" + binding.Format(options), "round.ini"));
  EXPECT_EQ(binding.Format(parsed), binding.Format(options));
  EXPECT_EQ(parsed.dimension(), 320 * 20);
}

}  // namespace
}  // namespace cylhon
