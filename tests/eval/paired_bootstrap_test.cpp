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

namespace cylhon {
namespace {

// The cluster bootstrap with one item per cluster is the item bootstrap: the same draws.
TEST(PairedClusterBootstrap, OneItemPerClusterIsThePairedBootstrap) {
  const Items items = MakeItems(80, 8);
  ClusteredScores a{items.good, items.is_human, {}}, b{items.poor, items.is_human, {}};
  for (size_t i = 0; i < items.is_human.size(); ++i) a.cluster.push_back(i), b.cluster.push_back(i);
  const Interval clustered =
      PairedClusterBootstrapDifference(a, b, items.is_human.size(), kAuc, 300, 9);
  const Interval plain =
      PairedBootstrapDifference(items.good, items.poor, items.is_human, kAuc, 300, 9);
  EXPECT_EQ(clustered.value, plain.value);
  EXPECT_EQ(clustered.low, plain.low);
  EXPECT_EQ(clustered.high, plain.high);
}

// Max-SPC (one score per cluster, the best of its views) against SPC (every view): views that
// are each worse than the cluster's best leave the difference positive; identical lists give 0.
TEST(PairedClusterBootstrap, ClustersCarryAllTheirViews) {
  const Items items = MakeItems(60, 10);
  ClusteredScores best{items.good, items.is_human, {}}, views;
  for (size_t i = 0; i < items.is_human.size(); ++i) {
    best.cluster.push_back(i);
    for (int view = 0; view < 3; ++view) {  // humans' views lower, objects' views as high
      views.scores.push_back(items.is_human[i] ? items.good[i] - 1.5 * (view + 1) : items.good[i]);
      views.is_human.push_back(items.is_human[i]);
      views.cluster.push_back(i);
    }
  }
  const Interval d = PairedClusterBootstrapDifference(best, views, 60, kAuc, 300, 12);
  EXPECT_GT(d.value, 0.0);
  EXPECT_EQ(Verdict(d), "holds");
  const Interval same = PairedClusterBootstrapDifference(views, views, 60, kAuc, 300, 12);
  EXPECT_EQ(same.low, 0.0);
  EXPECT_EQ(same.high, 0.0);
  EXPECT_EQ(Verdict(same), "not resolved at this size");
}

}  // namespace
}  // namespace cylhon
