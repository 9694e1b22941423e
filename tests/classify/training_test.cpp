// Training, scoring and the model file on a small generated problem: descriptors of 4 azimuth
// sectors × 4 orientation bins, where a human's sector pattern turns with its hypothesised front.
#include "classify/training.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>

#include "classify/candidate_scores.h"
#include "classify/svm_model.h"
#include "core/rng.h"

namespace cylhon {
namespace {

constexpr int kSectors = 4;
constexpr int kBins = 4;

inline void AddRow(DescriptorSet* set, const std::vector<float>& row, int label,
                   const std::string& subject, int view, float hypothesis_deg, int true_front,
                   float frontal_deg, const std::string& sample_id, int64_t candidate) {
  set->descriptors.insert(set->descriptors.end(), row.begin(), row.end());
  set->label.push_back(static_cast<int8_t>(label));
  set->subject.push_back(subject);
  set->view.push_back(static_cast<int8_t>(view));
  set->hypothesis_deg.push_back(hypothesis_deg);
  set->true_front.push_back(static_cast<int8_t>(true_front));
  set->frontal_deg.push_back(frontal_deg);
  set->sample_id.push_back(sample_id);
  set->candidate.push_back(candidate);
}

// Sector s of a human seen from its front holds mostly bin s; `shift` sectors of turn rotate it.
inline std::vector<float> HumanRow(int shift, Rng& rng, double noise) {
  std::uniform_real_distribution<float> jitter(0.0f, static_cast<float>(noise));
  std::vector<float> row(kSectors * kBins, 0.0f);
  for (int s = 0; s < kSectors; ++s) {
    const int seen_as = ((s + shift) % kSectors + kSectors) % kSectors;
    for (int b = 0; b < kBins; ++b) row[seen_as * kBins + b] = (b == s ? 1.0f : 0.0f) + jitter(rng);
  }
  return row;
}

inline std::vector<float> ObjectRow(Rng& rng) {
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  std::vector<float> row(kSectors * kBins, 0.0f);
  for (float& value : row) value = uniform(rng) < 0.3f ? 0.0f : uniform(rng);
  return row;
}

// `subjects` human and `subjects` object subjects, `samples` candidates each, 4 hypotheses per
// candidate (0, 90, 180, 270°), fronts at random multiples of 90°, plus the humans' true-front
// rows.
inline DescriptorSet MakeProblem(uint64_t seed, int subjects, int samples,
                                 const std::string& prefix, double noise = 0.4) {
  Rng rng(seed);
  std::uniform_int_distribution<int> quarter(0, 3);
  DescriptorSet set;
  set.dimension = kSectors * kBins;
  int64_t candidate = 0;
  for (int subject = 0; subject < subjects; ++subject) {
    for (int sample = 0; sample < samples; ++sample) {
      const std::string sample_id =
          prefix + "s" + std::to_string(subject) + "/" + std::to_string(sample);
      // A human.
      const int front = quarter(rng);
      const std::string human = prefix + "person" + std::to_string(subject);
      AddRow(&set, HumanRow(0, rng, noise), 1, human, -1, front * 90.0f, 1, front * 90.0f,
             sample_id, candidate);
      for (int h = 0; h < 4; ++h) {
        AddRow(&set, HumanRow(h - front, rng, noise), 1, human, -1, h * 90.0f, 0, front * 90.0f,
               sample_id, candidate);
      }
      ++candidate;
      // An object.
      const std::string object = prefix + "asset" + std::to_string(subject);
      for (int h = 0; h < 4; ++h) {
        AddRow(&set, ObjectRow(rng), 0, object, -1, h * 90.0f, 0, NAN, sample_id, candidate);
      }
      ++candidate;
    }
  }
  return set;
}

SvmOptions SmallGrid() {
  SvmOptions options;
  options.c_grid = "log2:-1:5:3";
  options.gamma_grid = "log2:-5:1:3";
  options.folds = 3;
  return options;
}

std::string TempFolder(const std::string& name) {
  const std::string folder =
      testing::TempDir() + "/cylhon_" + name + "_" + std::to_string(getpid());
  std::filesystem::create_directories(folder);
  return folder;
}

TEST(TrainingRows, HumansTrueFrontAndObjectHypotheses) {
  DescriptorSet set = MakeProblem(1, 2, 2, "");
  // A remnant must never train.
  AddRow(&set, std::vector<float>(set.dimension, 0.5f), -1, "", -1, 0.0f, 0, NAN, "x/0", 99);
  const std::vector<size_t> rows = TrainingRows(set);
  int humans = 0, objects = 0;
  for (size_t row : rows) {
    ASSERT_NE(set.label[row], -1);
    if (set.label[row] == 1) {
      EXPECT_EQ(set.true_front[row], 1);
      ++humans;
    } else {
      EXPECT_EQ(set.true_front[row], 0);
      ++objects;
    }
  }
  EXPECT_EQ(humans, 2 * 2);       // one true-front row per human candidate
  EXPECT_EQ(objects, 2 * 2 * 4);  // every hypothesis row of every object
}

TEST(Training, SeparableProblemGeneralisesToHeldOutSubjects) {
  const DescriptorSet train = MakeProblem(2, 6, 5, "train_");
  const DescriptorSet test = MakeProblem(3, 4, 5, "test_");
  TrainSummary summary;
  const SvmModel model = TrainClassifier(train, SmallGrid(), 7, 2, &summary);
  EXPECT_TRUE(summary.searched);
  EXPECT_EQ(summary.grid.folds, 3);
  EXPECT_EQ(summary.grid.points.size(), 9u);
  EXPECT_GT(summary.grid.criterion, 0.9);
  EXPECT_EQ(summary.human_rows, 30);
  EXPECT_EQ(summary.object_rows, 120);
  ASSERT_TRUE(model.has_probability());

  const std::vector<CandidateScore> scores = ScoreCandidates(test, ScoreRows(model, test, 2));
  ASSERT_EQ(scores.size(), 40u);
  int right = 0, humans = 0, fronts_right = 0;
  for (const CandidateScore& score : scores) {
    EXPECT_EQ(score.hypotheses, 4);
    EXPECT_GE(score.score, 0.0);
    EXPECT_LE(score.score, 1.0);
    right += (score.score >= 0.5) == (score.label == 1) ? 1 : 0;
    if (score.label == 1) {
      ++humans;
      fronts_right += std::fabs(score.best_hypothesis_deg - score.frontal_deg) < 1.0f ? 1 : 0;
    }
  }
  EXPECT_GE(right, 38) << "accuracy " << right << "/40";
  EXPECT_GE(fronts_right, humans - 1) << "orientation " << fronts_right << "/" << humans;
}

TEST(GridTies, RoundedToTheToleranceNaNNever) {
  // 0.99996 and 1.0 round to the same 1e-4 unit; 0.99994 does not; NaN never ties.
  EXPECT_EQ(TiedForBest({0.99996, 1.0, 0.9, NAN, 0.99994}), (std::vector<size_t>{0, 1}));
  EXPECT_EQ(TiedForBest({0.5, 0.7}), (std::vector<size_t>{1}));
  EXPECT_TRUE(TiedForBest({NAN, NAN}).empty());
  EXPECT_EQ(TiedForBest({0.91, 0.92, 0.89}, 0.05), (std::vector<size_t>{0, 1, 2}));  // all 18 units
}

// A problem every grid point separates perfectly: the criteria tie at 1.0000, and the stated rule
// (smallest C, then smallest γ) picks the point, not the float noise or the grid's order.
TEST(GridTies, ATieGoesToTheSmallestCThenTheSmallestGamma) {
  const DescriptorSet train = MakeProblem(21, 4, 3, "tie_", 0.05);
  SvmOptions options;
  options.c_grid = "16, 1, 4";  // not in increasing order: the rule, not the order, decides
  options.gamma_grid = "0.5, 0.125";
  options.folds = 2;
  const GridSearchResult result = GridSearch(train, TrainingRows(train), options, 3);
  std::vector<double> criteria;
  for (const GridPoint& point : result.points) criteria.push_back(point.criterion);
  const std::vector<size_t> tied = TiedForBest(criteria);
  ASSERT_GT(tied.size(), 1u) << "the constructed problem should tie";
  EXPECT_EQ(result.tied, static_cast<int>(tied.size()));
  double smallest_c = INFINITY, smallest_gamma = INFINITY;
  for (size_t i : tied) smallest_c = std::min(smallest_c, result.points[i].c);
  for (size_t i : tied)
    if (result.points[i].c == smallest_c)
      smallest_gamma = std::min(smallest_gamma, result.points[i].gamma);
  EXPECT_EQ(result.c, smallest_c);
  EXPECT_EQ(result.gamma, smallest_gamma);
  if (tied.size() == result.points.size()) {  // all tie: the corner of the grid
    EXPECT_EQ(result.c, 1.0);
    EXPECT_EQ(result.gamma, 0.125);
  }
}

TEST(Training, SameSeedSameModel) {
  const DescriptorSet train = MakeProblem(4, 4, 4, "");
  SvmOptions options;
  options.grid_search = false;
  const SvmModel first = TrainClassifier(train, options, 11);
  const SvmModel second = TrainClassifier(train, options, 11);
  for (size_t row = 0; row < train.rows(); ++row) {
    EXPECT_EQ(first.HumanProbability(train.Row(row), train.dimension),
              second.HumanProbability(train.Row(row), train.dimension));
  }
}

// The probability model fitted on subject-grouped folds: the final model is the one trained
// without a probability model, and P(human) is the fitted sigmoid of its decision value, whichever
// label libsvm saw first, before and after a save.
TEST(Training, ProbabilityFoldsFitPlattsSigmoidOnHeldOutSubjects) {
  const DescriptorSet humans_first = MakeProblem(8, 6, 4, "");
  // The same rows with every object row first: libsvm then holds the object label first.
  DescriptorSet objects_first;
  objects_first.dimension = humans_first.dimension;
  for (int human_pass = 0; human_pass < 2; ++human_pass) {
    for (size_t row = 0; row < humans_first.rows(); ++row) {
      if ((humans_first.label[row] == 1) != (human_pass == 1)) continue;
      AddRow(&objects_first,
             std::vector<float>(humans_first.Row(row), humans_first.Row(row) + humans_first.dimension),
             humans_first.label[row], humans_first.subject[row], humans_first.view[row],
             humans_first.hypothesis_deg[row], humans_first.true_front[row],
             humans_first.frontal_deg[row], humans_first.sample_id[row], humans_first.candidate[row]);
    }
  }
  const DescriptorSet test = MakeProblem(9, 3, 3, "test_");
  const std::string folder = TempFolder("platt_folds");
  for (const DescriptorSet* train : std::vector<const DescriptorSet*>{&humans_first, &objects_first}) {
    SvmOptions options;
    options.grid_search = false;
    options.gamma = 0.5;
    options.probability_folds = 2;
    TrainSummary summary;
    const SvmModel model = TrainClassifier(*train, options, 13, 2, &summary);
    ASSERT_TRUE(model.has_probability());
    EXPECT_EQ(summary.probability_folds, 2);
    EXPECT_LT(summary.platt.a, 0.0) << "P(human) must rise with the decision value";
    options.probability = false;
    const SvmModel plain = TrainClassifier(*train, options, 13);
    ASSERT_FALSE(plain.has_probability());
    model.Save(folder + "/model.svm");
    const SvmModel loaded = SvmModel::Load(folder + "/model.svm");
    for (size_t row = 0; row < test.rows(); ++row) {
      const double decision = model.DecisionValue(test.Row(row), test.dimension);
      EXPECT_EQ(decision, plain.DecisionValue(test.Row(row), test.dimension));
      const double expected =
          std::min(std::max(summary.platt.Probability(decision), 1e-7), 1.0 - 1e-7);
      EXPECT_NEAR(model.HumanProbability(test.Row(row), test.dimension), expected, 1e-12);
      EXPECT_NEAR(model.LibsvmHumanProbability(test.Row(row), test.dimension), expected, 1e-12);
      EXPECT_NEAR(loaded.HumanProbability(test.Row(row), test.dimension), expected, 1e-9);
    }
  }
  std::filesystem::remove_all(folder);
}

TEST(Training, ProbabilityFoldsNeedTwoSubjects) {
  DescriptorSet set = MakeProblem(10, 2, 3, "");
  for (auto& subject : set.subject) subject = "everyone";
  SvmOptions options;
  options.grid_search = false;
  options.probability_folds = 2;
  try {
    TrainClassifier(set, options, 1);
    ADD_FAILURE() << "trained a probability model on one subject";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("[svm] probability_folds"), std::string::npos)
        << error.what();
  }
}

TEST(Training, OneClassIsAnError) {
  DescriptorSet set = MakeProblem(5, 2, 2, "");
  for (auto& label : set.label) label = 0;
  EXPECT_THROW(TrainClassifier(set, SvmOptions(), 1), Error);
}

TEST(SvmModel, SaveLoadRoundTripGivesIdenticalProbabilities) {
  const DescriptorSet train = MakeProblem(6, 4, 4, "");
  SvmOptions options;
  options.grid_search = false;
  options.c = 4.0;
  options.gamma = 0.5;
  const SvmModel trained = TrainClassifier(train, options, 3);
  const std::string folder = TempFolder("svm_roundtrip");
  const std::string path = folder + "/model.svm";
  trained.Save(path);
  const SvmModel loaded = SvmModel::Load(path);
  EXPECT_TRUE(loaded.has_probability());
  EXPECT_EQ(loaded.support_vectors(), trained.support_vectors());
  const DescriptorSet test = MakeProblem(7, 3, 3, "");
  for (size_t row = 0; row < test.rows(); ++row) {
    EXPECT_EQ(loaded.HumanProbability(test.Row(row), test.dimension),
              trained.HumanProbability(test.Row(row), test.dimension));
    EXPECT_EQ(loaded.DecisionValue(test.Row(row), test.dimension),
              trained.DecisionValue(test.Row(row), test.dimension));
  }
  // Only the model is left in the folder (the temporary name was renamed).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder), {}), 1);
  std::filesystem::remove_all(folder);
}

TEST(SvmModel, ALinearModelScoresAsLibsvmWithOneDotProduct) {
  // The linear fast path (support vectors collapsed into one weight vector) against libsvm's own
  // evaluation, trained and reloaded.
  const DescriptorSet train = MakeProblem(6, 4, 4, "");
  SvmOptions options;
  options.kernel = SvmKernel::kLinear;
  options.grid_search = false;
  options.c = 4.0;
  const SvmModel trained = TrainClassifier(train, options, 3);
  const std::string folder = TempFolder("svm_linear");
  trained.Save(folder + "/model.svm");
  const SvmModel loaded = SvmModel::Load(folder + "/model.svm");
  const DescriptorSet test = MakeProblem(7, 3, 3, "");
  for (const SvmModel* model : {&trained, &loaded}) {
    ASSERT_TRUE(model->has_probability());
    for (size_t row = 0; row < test.rows(); ++row) {
      const double reference = model->LibsvmDecisionValue(test.Row(row), test.dimension);
      EXPECT_NEAR(model->DecisionValue(test.Row(row), test.dimension), reference,
                  1e-9 * (1 + std::abs(reference)));
      EXPECT_NEAR(model->HumanProbability(test.Row(row), test.dimension),
                  model->LibsvmHumanProbability(test.Row(row), test.dimension), 1e-9);
    }
  }
  std::filesystem::remove_all(folder);
}

TEST(SvmModel, LoadRefusesWhatIsNotAModel) {
  const std::string folder = TempFolder("svm_bad_model");
  EXPECT_THROW(SvmModel::Load(folder + "/missing.svm"), Error);
  std::ofstream(folder + "/junk.svm") << "this is not a model\n";
  EXPECT_THROW(SvmModel::Load(folder + "/junk.svm"), Error);
  std::filesystem::remove_all(folder);
}

// The shipped models are xz-compressed (models/*.svm.xz): loading one gives the model it was made
// from, leaves no decompressed copy behind, and a damaged one is refused naming the .xz file.
TEST(SvmModel, CompressedModelLoadsAsTheOriginalAndDamageIsNamed) {
  const DescriptorSet train = MakeProblem(6, 4, 4, "");
  SvmOptions options;
  options.grid_search = false;
  options.c = 4.0;
  options.gamma = 0.5;
  const SvmModel trained = TrainClassifier(train, options, 3);
  const std::string folder = TempFolder("svm_xz");
  trained.Save(folder + "/model.svm");
  ASSERT_EQ(std::system(("xz --threads=1 " + folder + "/model.svm").c_str()), 0);
  const auto temporary_models = [] {
    int count = 0;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
      count += entry.path().filename().string().rfind("cylhon-model-", 0) == 0;
    }
    return count;
  };
  const int before = temporary_models();
  const SvmModel loaded = SvmModel::Load(folder + "/model.svm.xz");
  EXPECT_EQ(temporary_models(), before);
  EXPECT_EQ(loaded.support_vectors(), trained.support_vectors());
  const DescriptorSet test = MakeProblem(7, 3, 3, "");
  for (size_t row = 0; row < test.rows(); ++row) {
    EXPECT_EQ(loaded.Score(test.Row(row), test.dimension),
              trained.Score(test.Row(row), test.dimension));
  }
  std::string bytes;
  {
    std::ifstream in(folder + "/model.svm.xz", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(folder + "/cut.svm.xz", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    SvmModel::Load(folder + "/cut.svm.xz");
    ADD_FAILURE() << "a truncated model loaded";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()).rfind(folder + "/cut.svm.xz: ", 0), 0u) << error.what();
  }
  // Plain text named .xz is not a compressed model.
  std::ofstream(folder + "/plain.svm.xz") << "svm_type c_svc\n";
  EXPECT_THROW(SvmModel::Load(folder + "/plain.svm.xz"), Error);
  EXPECT_EQ(temporary_models(), before);
  std::filesystem::remove_all(folder);
}

TEST(SvmModel, DebianSvmPredictAgreesWithOurLabels) {
  const char* svm_predict = "/usr/bin/svm-predict";
  if (!std::filesystem::exists(svm_predict)) {
    GTEST_SKIP() << svm_predict << " is absent (install Debian's libsvm-tools to run this test)";
  }
  const DescriptorSet train = MakeProblem(8, 4, 4, "");
  SvmOptions options;
  options.grid_search = false;
  options.c = 2.0;
  options.gamma = 0.25;
  const SvmModel model = TrainClassifier(train, options, 5);
  const std::string folder = TempFolder("svm_predict");
  model.Save(folder + "/model.svm");
  // Every row of a fresh problem, including the harder turned human hypotheses.
  const DescriptorSet test = MakeProblem(9, 3, 4, "", 0.9);
  std::vector<size_t> rows(test.rows());
  for (size_t row = 0; row < rows.size(); ++row) rows[row] = row;
  WriteLibsvmData(folder + "/test.txt", test, rows);

  const std::string command = std::string(svm_predict) + " -b 1 " + folder + "/test.txt " + folder +
                              "/model.svm " + folder + "/predicted.txt > " + folder +
                              "/log.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream predicted(folder + "/predicted.txt");
  std::string header;
  std::getline(predicted, header);  // "labels 1 0" (the model's label order)
  std::istringstream labels_line(header);
  std::string word;
  int first_label = -1;
  labels_line >> word >> first_label;
  ASSERT_EQ(word, "labels");
  int disagreements = 0, humans_predicted = 0;
  for (size_t row = 0; row < rows.size(); ++row) {
    int label = -1;
    double p_first = 0.0, p_second = 0.0;
    ASSERT_TRUE(predicted >> label >> p_first >> p_second) << "line " << row + 2;
    const double ours = model.HumanProbability(test.Row(row), test.dimension);
    const int our_label = ours >= 0.5 ? 1 : 0;
    disagreements += label != our_label ? 1 : 0;
    humans_predicted += our_label;
    EXPECT_NEAR(first_label == 1 ? p_first : p_second, ours, 1e-6) << "row " << row;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(humans_predicted, 0);
  EXPECT_LT(humans_predicted, static_cast<int>(rows.size()));
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace cylhon
