// The Table 2 plumbing that needs no recording: grouping a store's candidates with their per-Kinect
// parts, and the max-F1 threshold chosen on training scores.
#include "baselines/scene_baselines.h"

#include <gtest/gtest.h>

#include <random>


namespace cylhon {
namespace {

// F1 when predicting human for score >= threshold (computed here: the test links baselines only).
double F1At(const std::vector<double>& scores, const std::vector<bool>& is_human, double threshold) {
  double true_positives = 0, false_positives = 0, false_negatives = 0;
  for (size_t i = 0; i < scores.size(); ++i) {
    const bool predicted = scores[i] >= threshold;
    true_positives += predicted && is_human[i];
    false_positives += predicted && !is_human[i];
    false_negatives += !predicted && is_human[i];
  }
  const double denominator = 2 * true_positives + false_positives + false_negatives;
  return denominator > 0 ? 2 * true_positives / denominator : 0;
}

Candidate Cloud(const std::string& sample_id, int view, float x) {
  Candidate candidate;
  candidate.sample_id = sample_id;
  candidate.view = view;
  candidate.points_in_world = {Eigen::Vector3f(x, 1, 0), Eigen::Vector3f(x + 2, 1, 1)};
  return candidate;
}

TEST(SceneBaselines, GroupsCpcCandidatesWithTheirParts) {
  CandidateSet set;
  set.candidates = {Cloud("s0/0", -1, 0), Cloud("s0/0", 2, 0), Cloud("s0/0", -1, 4),
                    Cloud("s0/0", 1, 4),  Cloud("s0/0", 3, 4), Cloud("s1/0", -1, 8)};
  const auto samples = GroupBySample(set, 3);
  ASSERT_EQ(samples.size(), 2u);
  const auto& first = samples.at("s0/0");
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].index, 0);
  EXPECT_EQ(first[0].parts[0], nullptr);
  EXPECT_EQ(first[0].parts[1], &set.candidates[1]);
  EXPECT_EQ(first[1].parts[0], &set.candidates[3]);
  EXPECT_EQ(first[1].parts[2], &set.candidates[4]);
  EXPECT_NEAR(first[1].floor_xy.x(), 5.0, 1e-12);  // centroid of x = 4 and 6
  EXPECT_EQ(samples.at("s1/0")[0].index, 5);
}

TEST(SceneBaselines, BestThresholdMaximisesF1OnRandomScores) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> scores;
    std::vector<bool> is_human;
    for (int i = 0; i < 60; ++i) {
      const bool human = (rng() % 3) == 0;
      scores.push_back(noise(rng) + (human ? 1.5 : 0.0));
      is_human.push_back(human);
    }
    scores.push_back(kNoBaselineScore);  // an unseen candidate never sets the threshold
    is_human.push_back(true);
    double best_f1 = 0;
    const double threshold = BestF1Threshold(scores, is_human, &best_f1);
    EXPECT_GT(threshold, kNoBaselineScore);
    EXPECT_NEAR(F1At(scores, is_human, threshold), best_f1, 1e-12);
    for (double other : scores) {
      if (other <= kNoBaselineScore) continue;
      EXPECT_LE(F1At(scores, is_human, other), best_f1 + 1e-12);
    }
  }
}

}  // namespace
}  // namespace cylhon
