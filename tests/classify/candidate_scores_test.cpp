#include "classify/candidate_scores.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cylhon {
namespace {

void AddRow(DescriptorSet* set, int64_t candidate, int view, float hypothesis_deg, int true_front,
            int label) {
  set->descriptors.push_back(0.0f);
  set->label.push_back(static_cast<int8_t>(label));
  set->subject.push_back(label == 1 ? "person" : "asset");
  set->view.push_back(static_cast<int8_t>(view));
  set->hypothesis_deg.push_back(hypothesis_deg);
  set->true_front.push_back(static_cast<int8_t>(true_front));
  set->frontal_deg.push_back(label == 1 ? 90.0f : NAN);
  set->sample_id.push_back("s0/" + std::to_string(candidate));
  set->candidate.push_back(candidate);
}

TEST(ScoreCandidates, BestHypothesisWinsAndTrueFrontRowsAreIgnored) {
  DescriptorSet set;
  set.dimension = 1;
  std::vector<double> row_scores;
  auto add = [&](int64_t candidate, int view, float hypothesis_deg, int true_front, int label,
                 double score) {
    AddRow(&set, candidate, view, hypothesis_deg, true_front, label);
    row_scores.push_back(score);
  };
  add(0, -1, 90.0f, 1, 1, 0.99);  // true-front row: never a score
  add(0, -1, 0.0f, 0, 1, 0.40);
  add(0, -1, 90.0f, 0, 1, 0.80);
  add(0, -1, 180.0f, 0, 1, 0.80);  // a tie keeps the first
  add(0, -1, 270.0f, 0, 1, 0.10);
  add(0, 1, 0.0f, 0, 1, 0.30);  // the same candidate seen by Kinect 1 is its own entry
  add(0, 1, 90.0f, 0, 1, 0.60);
  add(0, 2, 0.0f, 0, 1, 0.70);
  add(1, -1, 0.0f, 0, 0, 0.20);
  add(1, -1, 90.0f, 0, 0, 0.25);

  const std::vector<CandidateScore> scores = ScoreCandidates(set, row_scores);
  ASSERT_EQ(scores.size(), 4u);
  EXPECT_EQ(scores[0].view, -1);
  EXPECT_DOUBLE_EQ(scores[0].score, 0.80);
  EXPECT_FLOAT_EQ(scores[0].best_hypothesis_deg, 90.0f);
  EXPECT_EQ(scores[0].hypotheses, 4);
  EXPECT_EQ(scores[0].label, 1);
  EXPECT_FLOAT_EQ(scores[0].frontal_deg, 90.0f);
  EXPECT_EQ(scores[1].view, 1);
  EXPECT_DOUBLE_EQ(scores[1].score, 0.60);
  EXPECT_EQ(scores[3].candidate, 1);
  EXPECT_DOUBLE_EQ(scores[3].score, 0.25);
  EXPECT_TRUE(std::isnan(scores[3].frontal_deg));

  // Max-SPC: the best single view per candidate (CPC left out).
  const std::vector<CandidateScore> max_spc = MaxOverViews(scores);
  ASSERT_EQ(max_spc.size(), 1u);
  EXPECT_EQ(max_spc[0].view, 0);
  EXPECT_DOUBLE_EQ(max_spc[0].score, 0.70);
  EXPECT_FLOAT_EQ(max_spc[0].best_hypothesis_deg, 0.0f);
}

// As reconstruct stores them: a cluster's Kinect parts are separate candidates of the same sample and
// subject; a remnant's part is not joined to anything.
TEST(CandidateScores, MaxOverViewsJoinsTheKinectPartsOfOneCluster) {
  std::vector<CandidateScore> scores(5);
  const int views[] = {1, 2, 3, 1, 2};
  const int64_t candidates[] = {1, 2, 3, 5, 6};
  const int labels[] = {1, 1, 1, -1, 1};
  const char* subjects[] = {"anna", "anna", "anna", "", "bob"};
  const double values[] = {0.3, 0.9, 0.5, 0.8, 0.4};
  for (int i = 0; i < 5; ++i) {
    scores[i].view = views[i];
    scores[i].candidate = candidates[i];
    scores[i].label = labels[i];
    scores[i].subject = subjects[i];
    scores[i].sample_id = i < 3 ? "s/0" : "s/1";
    scores[i].score = values[i];
  }
  const auto best = MaxOverViews(scores);
  ASSERT_EQ(best.size(), 3u);
  EXPECT_EQ(best[0].subject, "anna");
  EXPECT_DOUBLE_EQ(best[0].score, 0.9);
  EXPECT_EQ(best[1].label, -1);
  EXPECT_DOUBLE_EQ(best[1].score, 0.8);
  EXPECT_EQ(best[2].subject, "bob");
}

}  // namespace
}  // namespace cylhon
