#include "eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/rng.h"

namespace cylhon {
namespace {

// The Mann-Whitney statistic counted pair by pair: P(human > object) + 1/2 P(tie).
double NaiveMannWhitney(const std::vector<double>& scores, const std::vector<bool>& is_human) {
  double wins = 0.0;
  double pairs = 0.0;
  for (size_t h = 0; h < scores.size(); ++h) {
    if (!is_human[h]) continue;
    for (size_t o = 0; o < scores.size(); ++o) {
      if (is_human[o]) continue;
      pairs += 1.0;
      if (scores[h] > scores[o]) wins += 1.0;
      if (scores[h] == scores[o]) wins += 0.5;
    }
  }
  return wins / pairs;
}

struct Sample {
  std::vector<double> scores;
  std::vector<bool> is_human;
};

// Random scores on a coarse grid (so ties are common) with both classes present.
Sample RandomSample(Rng& rng, int size, int levels) {
  std::uniform_int_distribution<int> level(0, levels - 1);
  std::bernoulli_distribution human(0.4);
  Sample sample;
  for (int i = 0; i < size; ++i) {
    sample.scores.push_back(level(rng) / static_cast<double>(levels - 1));
    sample.is_human.push_back(human(rng));
  }
  sample.is_human[0] = true;
  sample.is_human[1] = false;
  return sample;
}

TEST(Confusion, HandCountedCase) {
  // humans: 0.9 (TP), 0.6 (TP), 0.2 (FN); objects: 0.7 (FP), 0.5 (FP, >= threshold), 0.1 (TN).
  const std::vector<double> scores = {0.9, 0.6, 0.2, 0.7, 0.5, 0.1};
  const std::vector<bool> is_human = {true, true, true, false, false, false};
  const Confusion confusion = ConfusionAt(scores, is_human, 0.5);
  EXPECT_EQ(confusion.true_positives, 2);
  EXPECT_EQ(confusion.false_negatives, 1);
  EXPECT_EQ(confusion.false_positives, 2);
  EXPECT_EQ(confusion.true_negatives, 1);
  EXPECT_DOUBLE_EQ(confusion.Precision(), 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(confusion.Recall(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(confusion.F1(), 2.0 * 0.5 * (2.0 / 3.0) / (0.5 + 2.0 / 3.0));
  EXPECT_DOUBLE_EQ(confusion.Accuracy(), 3.0 / 6.0);
  // A higher threshold turns the 0.6 human and the 0.5, 0.7 objects negative.
  const Confusion strict = ConfusionAt(scores, is_human, 0.8);
  EXPECT_EQ(strict.true_positives, 1);
  EXPECT_EQ(strict.false_positives, 0);
  EXPECT_DOUBLE_EQ(strict.Precision(), 1.0);
  EXPECT_DOUBLE_EQ(strict.Recall(), 1.0 / 3.0);
}

TEST(Confusion, EmptyDenominatorsGiveZero) {
  const Confusion none = ConfusionAt({0.1, 0.2}, {false, false}, 0.5);
  EXPECT_EQ(none.Precision(), 0.0);
  EXPECT_EQ(none.Recall(), 0.0);
  EXPECT_EQ(none.F1(), 0.0);
}

TEST(Auc, PerfectRankingIsOneAndReversedIsZero) {
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    Sample sample = RandomSample(rng, 30, 1000);
    // Humans above every object, then below every object.
    std::vector<double> perfect(sample.scores.size());
    std::vector<double> reversed(sample.scores.size());
    for (size_t i = 0; i < perfect.size(); ++i) {
      perfect[i] = sample.is_human[i] ? 1.0 + sample.scores[i] : sample.scores[i];
      reversed[i] = sample.is_human[i] ? sample.scores[i] : 1.0 + sample.scores[i];
    }
    EXPECT_DOUBLE_EQ(Auc(perfect, sample.is_human), 1.0);
    EXPECT_DOUBLE_EQ(Auc(reversed, sample.is_human), 0.0);
  }
}

TEST(Auc, EqualsNaiveMannWhitneyWithTies) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Sample sample = RandomSample(rng, 5 + trial % 40, 2 + trial % 7);
    EXPECT_NEAR(Auc(sample.scores, sample.is_human),
                NaiveMannWhitney(sample.scores, sample.is_human), 1e-12);
  }
}

TEST(Auc, AllTiedIsOneHalf) {
  EXPECT_DOUBLE_EQ(Auc({0.3, 0.3, 0.3, 0.3}, {true, false, true, false}), 0.5);
}

TEST(Auc, RandomScoresAverageOneHalf) {
  Rng rng(13);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double sum = 0.0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    Sample sample = RandomSample(rng, 100, 2);
    for (double& score : sample.scores) score = uniform(rng);
    sum += Auc(sample.scores, sample.is_human);
  }
  // Each AUC has a standard deviation of about 0.06, so the mean of 400 is within ~0.003 of 0.5.
  EXPECT_NEAR(sum / trials, 0.5, 0.015);
}

TEST(Auc, UndefinedWithoutBothClasses) {
  EXPECT_TRUE(std::isnan(Auc({0.1, 0.9}, {true, true})));
  EXPECT_TRUE(RocCurve({0.1, 0.9}, {false, false}).empty());
}

TEST(RocCurve, RunsFromOriginToOneOneMonotonically) {
  Rng rng(17);
  for (int trial = 0; trial < 50; ++trial) {
    const Sample sample = RandomSample(rng, 40, 5);
    const std::vector<RocPoint> curve = RocCurve(sample.scores, sample.is_human);
    ASSERT_GE(curve.size(), 2u);
    EXPECT_EQ(curve.front().false_positive_rate, 0.0);
    EXPECT_EQ(curve.front().true_positive_rate, 0.0);
    EXPECT_DOUBLE_EQ(curve.back().false_positive_rate, 1.0);
    EXPECT_DOUBLE_EQ(curve.back().true_positive_rate, 1.0);
    for (size_t i = 1; i < curve.size(); ++i) {
      EXPECT_GE(curve[i].false_positive_rate, curve[i - 1].false_positive_rate);
      EXPECT_GE(curve[i].true_positive_rate, curve[i - 1].true_positive_rate);
      EXPECT_LT(curve[i].threshold, curve[i - 1].threshold);
    }
  }
}

TEST(Bootstrap, IsSeededAndBracketsThePointValue) {
  Rng rng(19);
  Sample sample = RandomSample(rng, 200, 1000);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (size_t i = 0; i < sample.scores.size(); ++i) {
    sample.scores[i] = (sample.is_human[i] ? 0.7 : 0.3) + noise(rng);
  }
  const Interval first = BootstrapInterval(sample.scores, sample.is_human, Auc, 300, 42);
  const Interval again = BootstrapInterval(sample.scores, sample.is_human, Auc, 300, 42);
  const Interval other = BootstrapInterval(sample.scores, sample.is_human, Auc, 300, 43);
  EXPECT_EQ(first.low, again.low);
  EXPECT_EQ(first.high, again.high);
  EXPECT_NE(first.low, other.low);
  EXPECT_LT(first.low, first.value);
  EXPECT_GT(first.high, first.value);
  EXPECT_LT(first.high - first.low, 0.3);

  const ClassificationSummary summary =
      SummariseClassification(sample.scores, sample.is_human, 0.5, 200, 5);
  for (const Interval* interval :
       {&summary.precision, &summary.recall, &summary.f1, &summary.auc}) {
    EXPECT_LE(interval->low, interval->value);
    EXPECT_GE(interval->high, interval->value);
  }
  EXPECT_DOUBLE_EQ(summary.f1.value, summary.confusion.F1());
}

TEST(Bootstrap, ZeroReplicatesCollapseToThePointValue) {
  const Interval interval = BootstrapInterval({0.2, 0.8, 0.6}, {false, true, false}, Auc, 0, 1);
  EXPECT_EQ(interval.low, interval.value);
  EXPECT_EQ(interval.high, interval.value);
}

}  // namespace
}  // namespace cylhon
