// Paired bootstrap differences: zero for a method against itself, the right sign for a better and a
// worse method, one resample per replicate for both methods, reproducible from the seed.
#include "eval/paired_bootstrap.h"

#include <gtest/gtest.h>

#include <random>

namespace cylhon {
namespace {

struct Items {
  std::vector<bool> is_human;
  std::vector<double> good, poor;  // good separates the classes; poor barely does
};

Items MakeItems(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Items items;
  for (int i = 0; i < n; ++i) {
    const bool human = i % 2 == 0;
    items.is_human.push_back(human);
    items.good.push_back((human ? 2.0 : 0.0) + noise(rng));
    items.poor.push_back((human ? 0.3 : 0.0) + noise(rng));
  }
  return items;
}

const Statistic kAuc = [](const std::vector<double>& s, const std::vector<bool>& h) {
  return Auc(s, h);
};

TEST(PairedBootstrap, AMethodAgainstItselfDiffersByExactlyZero) {
  const Items items = MakeItems(100, 1);
  const Interval d =
      PairedBootstrapDifference(items.good, items.good, items.is_human, kAuc, 200, 7);
  EXPECT_EQ(d.value, 0.0);
  EXPECT_EQ(d.low, 0.0);  // paired: every replicate compares the same resample with itself
  EXPECT_EQ(d.high, 0.0);
  EXPECT_EQ(Verdict(d), "not resolved at this size");
}

TEST(PairedBootstrap, ABetterMethodHoldsAndTheSwapIsReversed) {
  const Items items = MakeItems(128, 2);
  const Interval better =
      PairedBootstrapDifference(items.good, items.poor, items.is_human, kAuc, 500, 3);
  EXPECT_GT(better.value, 0.2);
  EXPECT_LE(better.low, better.value);
  EXPECT_GE(better.high, better.value);
  EXPECT_EQ(Verdict(better), "holds");
  const Interval worse =
      PairedBootstrapDifference(items.poor, items.good, items.is_human, kAuc, 500, 3);
  EXPECT_EQ(Verdict(worse), "reversed");
  // The same resamples: the swapped difference is the mirror image.
  EXPECT_NEAR(worse.low, -better.high, 1e-12);
  EXPECT_NEAR(worse.high, -better.low, 1e-12);
}

TEST(PairedBootstrap, PairingNarrowsTheIntervalAgainstUnpairedResamples) {
  // Two nearly identical methods: unpaired intervals of each AUC overlap widely, while the paired
  // interval of the difference is tight around the small true difference.
  Items items = MakeItems(200, 4);
  std::vector<double> shifted = items.good;
  for (size_t i = 0; i < shifted.size(); ++i) shifted[i] += items.is_human[i] ? 0.05 : 0.0;
  const Interval d = PairedBootstrapDifference(shifted, items.good, items.is_human, kAuc, 500, 5);
  const Interval single = BootstrapInterval(items.good, items.is_human, kAuc, 500, 5);
  EXPECT_LT(d.high - d.low, 0.5 * (single.high - single.low));
  EXPECT_GE(d.low, 0.0);  // shifting humans up never lowers the AUC
}

TEST(PairedBootstrap, SameSeedSameInterval) {
  const Items items = MakeItems(60, 6);
  const Interval a =
      PairedBootstrapDifference(items.good, items.poor, items.is_human, kAuc, 100, 11);
  const Interval b =
      PairedBootstrapDifference(items.good, items.poor, items.is_human, kAuc, 100, 11);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
}

}  // namespace
}  // namespace cylhon
