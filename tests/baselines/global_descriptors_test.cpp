// ESF / VFH baselines: fixed lengths (640, 308), finite values, deterministic ESF, and a
// DescriptorSet laid out for the SVM protocol (humans' true-front rows).
#include "baselines/global_descriptors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cylhon {
namespace {

Candidate RandomCylinder(uint64_t seed, int label) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), up(0, 1.7), radius(0.15, 0.25);
  Candidate candidate;
  for (int i = 0; i < 800; ++i) {
    const double a = angle(rng), r = radius(rng);
    candidate.points_in_world.emplace_back(r * std::cos(a), r * std::sin(a), up(rng));
    candidate.normals_in_world.emplace_back(std::cos(a), std::sin(a), 0);
  }
  candidate.label = label;
  candidate.sample_id = "s" + std::to_string(seed) + "/0";
  candidate.subject = label == 1 ? "person" + std::to_string(seed) : "chair";
  return candidate;
}

TEST(GlobalDescriptors, FixedLengthsAndFiniteValuesOnRandomClouds) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Candidate candidate = RandomCylinder(seed, 1);
    for (const auto kind : {GlobalDescriptorKind::kEsf, GlobalDescriptorKind::kVfh}) {
      const std::vector<float> values = GlobalDescriptor(candidate, kind, seed);
      ASSERT_EQ(int(values.size()), GlobalDescriptorDimension(kind)) << GlobalDescriptorName(kind);
      double sum = 0;
      for (float value : values) {
        ASSERT_TRUE(std::isfinite(value)) << GlobalDescriptorName(kind);
        sum += value;
      }
      EXPECT_GT(sum, 0.0) << GlobalDescriptorName(kind);
    }
  }
  EXPECT_EQ(GlobalDescriptorDimension(GlobalDescriptorKind::kEsf), 640);
  EXPECT_EQ(GlobalDescriptorDimension(GlobalDescriptorKind::kVfh), 308);
}

TEST(GlobalDescriptors, EsfIsDeterministicPerSeed) {
  const Candidate candidate = RandomCylinder(9, 0);
  const auto first = GlobalDescriptor(candidate, GlobalDescriptorKind::kEsf, 42);
  const auto again = GlobalDescriptor(candidate, GlobalDescriptorKind::kEsf, 42);
  EXPECT_EQ(first, again);
}

TEST(GlobalDescriptors, SetHasTrueFrontRowsForHumansOnly) {
  CandidateSet set;
  set.candidates = {RandomCylinder(1, 1), RandomCylinder(2, 0), RandomCylinder(3, -1)};
  Candidate single_view = RandomCylinder(4, 1);
  single_view.view = 2;  // not a CPC cloud: skipped
  set.candidates.push_back(single_view);
  const DescriptorSet out = DescribeGlobal(set, GlobalDescriptorKind::kVfh, 5);
  ASSERT_EQ(out.rows(), 4u);  // human ×2, object, remnant
  EXPECT_EQ(out.dimension, 308);
  EXPECT_EQ(out.descriptors.size(), 4u * 308);
  EXPECT_EQ(out.true_front[0] + out.true_front[1], 1);
  EXPECT_EQ(out.true_front[2], 0);
  EXPECT_EQ(out.candidate[2], 1);
  EXPECT_THROW(GlobalDescriptor(Candidate(), GlobalDescriptorKind::kEsf, 1), std::runtime_error);
}

}  // namespace
}  // namespace cylhon
