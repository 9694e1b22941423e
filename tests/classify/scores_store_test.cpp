#include "classify/scores_store.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace cylhon {
namespace {

TEST(ScoresStore, RoundTripKeepsEveryField) {
  const std::string folder = testing::TempDir() + "/cylhon_scores_" + std::to_string(getpid());
  std::filesystem::remove_all(folder);
  ScoreSet set;
  set.attributes["model"] = "models/model.svm";
  CandidateScore human;
  human.candidate = 3;
  human.view = -1;
  human.sample_id = "s001/0004";
  human.subject = "person7";
  human.label = 1;
  human.frontal_deg = 87.5f;
  human.score = 0.123456789012345;
  human.best_hypothesis_deg = 90.0f;
  human.hypotheses = 4;
  CandidateScore object = human;
  object.candidate = 4;
  object.view = 2;
  object.subject = "asset_chair";
  object.label = 0;
  object.frontal_deg = NAN;
  object.score = 0.01;
  set.scores = {human, object};
  const std::string path = folder + "/scores.h5";
  WriteScores(path, set);

  const ScoreSet read = ReadScores(path);
  EXPECT_EQ(read.attributes.at("cylhon_store"), "scores");
  EXPECT_EQ(read.attributes.at("model"), "models/model.svm");
  EXPECT_EQ(read.attributes.count("git_commit"), 1u);
  ASSERT_EQ(read.scores.size(), 2u);
  EXPECT_EQ(read.scores[0].score, human.score);
  EXPECT_EQ(read.scores[0].sample_id, "s001/0004");
  EXPECT_EQ(read.scores[0].subject, "person7");
  EXPECT_EQ(read.scores[0].candidate, 3);
  EXPECT_EQ(read.scores[0].hypotheses, 4);
  EXPECT_EQ(read.scores[0].frontal_deg, 87.5f);
  EXPECT_EQ(read.scores[0].best_hypothesis_deg, 90.0f);
  EXPECT_EQ(read.scores[1].view, 2);
  EXPECT_EQ(read.scores[1].label, 0);
  EXPECT_TRUE(std::isnan(read.scores[1].frontal_deg));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder), {}), 1);

  std::ofstream(folder + "/junk.h5") << "not hdf5";
  EXPECT_THROW(ReadScores(folder + "/junk.h5"), Error);
  EXPECT_THROW(ReadScores(folder + "/missing.h5"), Error);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace cylhon
