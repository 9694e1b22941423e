// The paired verdicts on hand-made scores: methods are paired by candidate (or by cluster for
// single views) whatever their order; a method against itself is "not resolved" with an interval
// that holds 0; a method better on every item "holds"; and the Table 1 tie rule picks the stated
// value.
#include "experiments/verdicts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace cylhon {
namespace {

ExperimentSetup SmallSetup() {
  ExperimentSetup setup;
  setup.eval.bootstrap_replicates = 300;
  setup.seed = 5;
  return setup;
}

CandidateScore Score(int64_t candidate, int label, double score, int view = -1,
                     const std::string& subject = "") {
  CandidateScore out;
  out.candidate = candidate;
  out.view = view;
  out.sample_id = "s/" + std::to_string(candidate);
  out.subject =
      subject.empty() ? (label == 1 ? "person" : "asset") + std::to_string(candidate) : subject;
  out.label = label;
  out.score = score;
  return out;
}

// 40 people and 40 objects with overlapping scores (an imperfect method), plus one remnant.
std::vector<CandidateScore> Mediocre(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<CandidateScore> scores;
  for (int64_t c = 0; c < 80; ++c) {
    const int label = c % 2 == 0 ? 1 : 0;
    scores.push_back(Score(c, label, label ? 0.3 + 0.6 * unit(rng) : 0.1 + 0.6 * unit(rng)));
  }
  scores.push_back(Score(99, -1, 0.99));
  return scores;
}

TEST(Verdicts, AMethodAgainstItselfIsNotResolvedAroundZero) {
  const ExperimentSetup setup = SmallSetup();
  const auto scores = Mediocre(1);
  auto shuffled = scores;  // the same scores in another order: paired by candidate, not position
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937_64(2));
  const auto verdicts =
      CompareOnSameCandidates(setup, "a > a", "test", {"a", &scores, 0.5}, {"a'", &shuffled, 0.5});
  ASSERT_EQ(verdicts.size(), 2u);
  for (const ClaimVerdict& v : verdicts) {
    EXPECT_EQ(v.verdict, "not resolved at this size") << v.statistic;
    EXPECT_LE(v.difference.low, 0.0);
    EXPECT_GE(v.difference.high, 0.0);
    EXPECT_EQ(v.difference.value, 0.0);
    EXPECT_EQ(v.items, 80);  // the remnant is left out
    EXPECT_EQ(v.humans, 40);
    EXPECT_EQ(v.unpaired, 0);
  }
  EXPECT_EQ(verdicts[0].statistic, "auc");
  EXPECT_EQ(verdicts[1].statistic, "f1");
}

TEST(Verdicts, AMethodBetterOnEveryItemHoldsAndTheSwapIsReversed) {
  const ExperimentSetup setup = SmallSetup();
  const auto worse = Mediocre(3);
  std::vector<CandidateScore> better;
  for (const CandidateScore& score : worse) {  // every person certain, every object rejected
    CandidateScore improved = score;
    improved.score = score.label == 1 ? 0.95 + 0.01 * (score.candidate % 3) : 0.05;
    better.push_back(improved);
  }
  better.pop_back();  // the remnant, and a candidate the other method never scored:
  better.push_back(Score(200, 1, 0.97));
  const auto verdicts =
      CompareOnSameCandidates(setup, "b > w", "test", {"b", &better, 0.5}, {"w", &worse, 0.5});
  for (const ClaimVerdict& v : verdicts) {
    EXPECT_EQ(v.verdict, "holds") << v.statistic << " [" << v.difference.low << ", "
                                  << v.difference.high << "]";
    EXPECT_GT(v.difference.low, 0.0);
    EXPECT_EQ(v.items, 80);
    EXPECT_EQ(v.unpaired, 1);  // candidate 200
  }
  const auto swapped =
      CompareOnSameCandidates(setup, "w > b", "test", {"w", &worse, 0.5}, {"b", &better, 0.5});
  for (const ClaimVerdict& v : swapped) EXPECT_EQ(v.verdict, "reversed") << v.statistic;
}

TEST(Verdicts, EachMethodsFIsAtItsOwnThreshold) {
  // The same ranking on another scale (a HOG-like decision value): with each method's threshold
  // the two are the same detector, so both differences are exactly 0.
  const ExperimentSetup setup = SmallSetup();
  const auto probability = Mediocre(4);
  auto decision = probability;
  for (CandidateScore& score : decision) score.score = 10.0 * score.score - 7.0;
  const auto verdicts = CompareOnSameCandidates(setup, "p > d", "test", {"p", &probability, 0.5},
                                                {"d", &decision, -2.0});
  for (const ClaimVerdict& v : verdicts) {
    EXPECT_NEAR(v.difference.value, 0.0, 1e-12) << v.statistic;
    EXPECT_EQ(v.verdict, "not resolved at this size");
  }
}

TEST(Verdicts, SingleViewsPairWithTheirClusters) {
  // SPC: three Kinect views per person/object; Max-SPC: the best of them. Clusters join by
  // (sample, subject), whatever the candidate indices (each Kinect's part is its own candidate).
  const ExperimentSetup setup = SmallSetup();
  std::vector<CandidateScore> spc;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int cluster = 0; cluster < 40; ++cluster) {
    const int label = cluster % 2;
    for (int view = 1; view <= 3; ++view) {
      CandidateScore score =
          Score(100 * view + cluster, label, label ? 0.2 + 0.7 * unit(rng) : 0.6 * unit(rng), view,
                (label ? "person" : "asset") + std::to_string(cluster));
      score.sample_id = "s/" + std::to_string(cluster);
      spc.push_back(score);
    }
  }
  const auto max_spc = MaxOverViews(spc);
  ASSERT_EQ(max_spc.size(), 40u);
  const auto verdicts = CompareOnSameClusters(setup, "Max-SPC > SPC", "test",
                                              {"Max-SPC", &max_spc, 0.5}, {"SPC", &spc, 0.5});
  ASSERT_EQ(verdicts.size(), 2u);
  EXPECT_EQ(verdicts[0].items, 40);  // clusters, not views
  EXPECT_EQ(verdicts[0].humans, 20);
  EXPECT_EQ(verdicts[0].unpaired, 0);
  EXPECT_EQ(verdicts[0].pairing, "cluster");
  // SPC against itself, as clusters: exactly 0.
  for (const ClaimVerdict& v :
       CompareOnSameClusters(setup, "SPC > SPC", "test", {"SPC", &spc, 0.5}, {"SPC", &spc, 0.5})) {
    EXPECT_EQ(v.difference.low, 0.0);
    EXPECT_EQ(v.difference.high, 0.0);
    EXPECT_EQ(v.verdict, "not resolved at this size");
  }
  // Same config and seed: the same bytes.
  EXPECT_EQ(VerdictsCsv(verdicts, setup),
            VerdictsCsv(CompareOnSameClusters(setup, "Max-SPC > SPC", "test",
                                              {"Max-SPC", &max_spc, 0.5}, {"SPC", &spc, 0.5}),
                        setup));
}

TEST(SweepTies, ATieGoesToThePaperValueElseTheFirstListed) {
  // 0.99996 and 1.0 tie at 1e-4; the paper's 0.5 is among them.
  SweepChoice choice =
      ChooseSweepValue({0.99, 0.99996, 1.0, 0.9}, {"0.3", "0.4", "0.5", "0.6"}, "0.5");
  EXPECT_EQ(choice.index, 2);
  EXPECT_EQ(choice.tied, (std::vector<size_t>{1, 2}));
  EXPECT_TRUE(choice.paper_among_tied);
  // Float noise above the paper's value does not beat it.
  choice = ChooseSweepValue({1.0, 0.99999999}, {"cube", "octahedron"}, "octahedron");
  EXPECT_EQ(choice.index, 1);
  // The paper's value not among the tied: the first listed of them.
  choice = ChooseSweepValue({0.97, 1.0, 0.99998}, {"0.3", "0.4", "0.5"}, "0.3");
  EXPECT_EQ(choice.index, 1);
  EXPECT_FALSE(choice.paper_among_tied);
  // No tie: the best.
  choice = ChooseSweepValue({0.8, 0.95, 0.9}, {"a", "b", "c"}, "c");
  EXPECT_EQ(choice.index, 1);
  EXPECT_EQ(choice.tied.size(), 1u);
}

}  // namespace
}  // namespace cylhon
