// The RBF fast path (support vectors as one dense matrix, many rows one matrix product) against
// libsvm's own evaluation: a model trained here on descriptor-like rows, the same model saved and
// reloaded, and the shipped complete-cloud detector (679 support vectors × 2560 values).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "classify/svm_model.h"
#include "core/rng.h"

namespace cylhon {
namespace {

// Rows shaped like CylHON descriptors: `blocks` blocks of `faces` bins, each block empty (zeros)
// or L1-normalised. A human's blocks favour the bin of their index, an object's are uniform.
std::vector<float> DescriptorLikeRow(Rng& rng, int blocks, int faces, bool human) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<float> row(size_t(blocks) * faces, 0.0f);
  for (int b = 0; b < blocks; ++b) {
    if (unit(rng) < 0.4f) continue;  // an empty block
    float sum = 0;
    for (int f = 0; f < faces; ++f) {
      float& value = row[size_t(b) * faces + f];
      value = unit(rng) < 0.3f ? 0.0f : unit(rng) + (human && f == b % faces ? 2.0f : 0.0f);
      sum += value;
    }
    if (sum > 0)
      for (int f = 0; f < faces; ++f) row[size_t(b) * faces + f] /= sum;
  }
  return row;
}

// Rows of no particular shape: uniform values, a third of them zero.
std::vector<float> RandomRow(Rng& rng, int dimension) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<float> row(dimension);
  for (float& value : row) value = unit(rng) < 0.33f ? 0.0f : unit(rng);
  return row;
}

DescriptorSet TrainingSet(uint64_t seed, int rows, int blocks, int faces) {
  Rng rng(seed);
  DescriptorSet set;
  set.dimension = blocks * faces;
  for (int r = 0; r < rows; ++r) {
    const bool human = r % 3 == 0;
    const std::vector<float> row = DescriptorLikeRow(rng, blocks, faces, human);
    set.descriptors.insert(set.descriptors.end(), row.begin(), row.end());
    set.label.push_back(human ? 1 : 0);
    set.subject.push_back("s" + std::to_string(r % 7));
    set.view.push_back(-1);
    set.hypothesis_deg.push_back(0.0f);
    set.true_front.push_back(0);
    set.frontal_deg.push_back(NAN);
    set.sample_id.push_back("r" + std::to_string(r));
    set.candidate.push_back(r);
  }
  return set;
}

// An RBF model (C 4, γ 0.5) trained on every row of `train`.
SvmModel TrainedOnEveryRow(const DescriptorSet& train, bool probability) {
  std::vector<size_t> all(train.rows());
  for (size_t r = 0; r < all.size(); ++r) all[r] = r;
  SvmTrainParams params;
  params.gamma = 0.5;
  params.c = 4.0;
  params.probability = probability;
  return SvmModel::Train(train, all, params, 3);
}

struct Worst {
  double decision = 0, probability = 0;
};

// Every way of scoring `rows` (one by one, and as batches of 1, 4 and all rows) against libsvm's.
void ExpectScoresAsLibsvm(const SvmModel& model, const std::vector<float>& rows, int dimension,
                          Worst* worst) {
  const int count = static_cast<int>(rows.size() / dimension);
  std::vector<double> reference(count), reference_probability(count);
  for (int r = 0; r < count; ++r) {
    reference[r] = model.LibsvmDecisionValue(rows.data() + size_t(r) * dimension, dimension);
    reference_probability[r] =
        model.LibsvmHumanProbability(rows.data() + size_t(r) * dimension, dimension);
  }
  for (int batch : {1, 4, count}) {
    std::vector<double> decisions(count), scores(count);
    for (int first = 0; first < count; first += batch) {
      const int n = std::min(batch, count - first);
      model.DecisionValues(rows.data() + size_t(first) * dimension, n, dimension,
                           decisions.data() + first);
      model.Scores(rows.data() + size_t(first) * dimension, n, dimension, scores.data() + first);
    }
    for (int r = 0; r < count; ++r) {
      const float* row = rows.data() + size_t(r) * dimension;
      // One row at a time is libsvm's own evaluation: the same bits (every committed result).
      EXPECT_EQ(model.DecisionValue(row, dimension), reference[r]) << "row " << r;
      EXPECT_EQ(model.Score(row, dimension), reference_probability[r]) << "row " << r;
      for (double decision : {decisions[r], model.DecisionValue(row, dimension)}) {
        EXPECT_NEAR(decision, reference[r], 1e-9 * (1 + std::abs(reference[r]))) << "row " << r;
        worst->decision = std::max(worst->decision, std::abs(decision - reference[r]));
      }
      for (double probability : {scores[r], model.HumanProbability(row, dimension)}) {
        EXPECT_NEAR(probability, reference_probability[r], 1e-9) << "row " << r;
        worst->probability =
            std::max(worst->probability, std::abs(probability - reference_probability[r]));
      }
    }
  }
}

// The batch scores are the same bits whatever cache sizes Eigen believes the CPU has (it sizes its
// product's panels from them; RbfFirstLabelDecisions chunks the depth so that does not matter), as
// on machines whose CPUID reports other caches. 640 values: five depth chunks.
TEST(SvmModel, BatchScoresDoNotDependOnTheCpuCacheSizes) {
  constexpr int kBlocks = 80, kFaces = 8, kDimension = kBlocks * kFaces;
  const SvmModel model =
      TrainedOnEveryRow(TrainingSet(9, 240, kBlocks, kFaces), /*probability=*/false);
  ASSERT_GT(model.support_vectors(), 20);
  Rng rng(23);
  std::vector<float> rows;
  constexpr int kRows = 100;
  for (int r = 0; r < kRows; ++r) {
    const std::vector<float> row = DescriptorLikeRow(rng, kBlocks, kFaces, r % 2 == 0);
    rows.insert(rows.end(), row.begin(), row.end());
  }
  const std::ptrdiff_t l1 = Eigen::l1CacheSize(), l2 = Eigen::l2CacheSize(),
                       l3 = Eigen::l3CacheSize();
  std::vector<std::vector<double>> scores;
  for (const auto& [c1, c2, c3] : std::vector<std::tuple<std::ptrdiff_t, std::ptrdiff_t, std::ptrdiff_t>>{
           {16 * 1024, 256 * 1024, 4 << 20}, {32 * 1024, 512 * 1024, 256 << 20},
           {48 * 1024, 2 << 20, 32 << 20}, {64 * 1024, 1 << 20, 16 << 20}}) {
    Eigen::setCpuCacheSizes(c1, c2, c3);
    scores.emplace_back(kRows);
    model.DecisionValues(rows.data(), kRows, kDimension, scores.back().data());
  }
  Eigen::setCpuCacheSizes(l1, l2, l3);
  for (size_t i = 1; i < scores.size(); ++i) {
    for (int r = 0; r < kRows; ++r) {
      EXPECT_EQ(std::memcmp(&scores[i][r], &scores[0][r], sizeof(double)), 0)
          << "cache sizes " << i << ", row " << r << ": " << scores[i][r] << " vs " << scores[0][r];
    }
  }
}

TEST(SvmModel, AnRbfModelScoresAsLibsvmWithOneMatrixProduct) {
  constexpr int kBlocks = 40, kFaces = 8, kDimension = kBlocks * kFaces;
  const SvmModel trained =
      TrainedOnEveryRow(TrainingSet(5, 300, kBlocks, kFaces), /*probability=*/true);
  ASSERT_GT(trained.support_vectors(), 20);
  const std::string folder =
      (std::filesystem::temp_directory_path() / ("svm_batch_" + std::to_string(::getpid())))
          .string();
  std::filesystem::create_directories(folder);
  trained.Save(folder + "/model.svm");
  const SvmModel loaded = SvmModel::Load(folder + "/model.svm");
  std::filesystem::remove_all(folder);

  Rng rng(17);
  std::vector<float> like, random;
  for (int r = 0; r < 64; ++r) {
    const std::vector<float> a = DescriptorLikeRow(rng, kBlocks, kFaces, r % 2 == 0);
    like.insert(like.end(), a.begin(), a.end());
    const std::vector<float> b = RandomRow(rng, kDimension);
    random.insert(random.end(), b.begin(), b.end());
  }
  Worst worst;
  for (const SvmModel* model : {&trained, &loaded}) {
    ASSERT_TRUE(model->has_probability());
    ExpectScoresAsLibsvm(*model, like, kDimension, &worst);
    ExpectScoresAsLibsvm(*model, random, kDimension, &worst);
  }
  // Rows longer than the largest feature index (the extra values count in |x|²) and shorter.
  for (int dimension : {kDimension + 16, kDimension - 24}) {
    std::vector<float> rows;
    for (int r = 0; r < 8; ++r) {
      const std::vector<float> row = RandomRow(rng, dimension);
      rows.insert(rows.end(), row.begin(), row.end());
    }
    ExpectScoresAsLibsvm(trained, rows, dimension, &worst);
  }
  std::printf("trained RBF model (%d SVs): largest |decision - libsvm| %.3g, |P - libsvm| %.3g\n",
              trained.support_vectors(), worst.decision, worst.probability);
}

TEST(SvmModel, TheShippedRbfDetectorScoresAsLibsvmWithOneMatrixProduct) {
  const std::string path = std::string(CYLHON_SOURCE_DIR) + "/models/cpc.svm.xz";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not in the source tree";
  const SvmModel model = SvmModel::Load(path);
  ASSERT_TRUE(model.has_probability());
  constexpr int kDimension = 2560;
  ASSERT_EQ(model.max_feature_index() <= kDimension, true);
  Rng rng(23);
  std::vector<float> rows;
  for (int r = 0; r < 24; ++r) {
    const std::vector<float> row = DescriptorLikeRow(rng, 320, 8, r % 2 == 0);
    rows.insert(rows.end(), row.begin(), row.end());
  }
  Worst worst;
  ExpectScoresAsLibsvm(model, rows, kDimension, &worst);
  std::printf("shipped cpc model (%d SVs): largest |decision - libsvm| %.3g, |P - libsvm| %.3g\n",
              model.support_vectors(), worst.decision, worst.probability);
}

// LibsvmValue's arithmetic path against what it stands for, printf's %.8g read back by strtod:
// 2^21 consecutive floats from 0.1, random floats of [1e-16, 1e8) and the floats next to powers of
// ten.
double PrintfValue(float value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.8g", static_cast<double>(value));
  return std::strtod(buffer, nullptr);
}

TEST(LibsvmValue, IsPrintfsEightDigitsReadBack) {
  int64_t differing = 0, checked = 0;
  const auto check = [&](float value) {
    ++checked;
    const double fast = LibsvmValue(value), slow = PrintfValue(value);
    if (std::memcmp(&fast, &slow, sizeof(double)) != 0 && ++differing <= 5) {
      ADD_FAILURE() << std::hexfloat << value << ": " << fast << " vs " << slow;
    }
  };
  float value = 0.1f;
  for (int step = 0; step < (1 << 21); ++step, value = std::nextafter(value, 1.0f)) check(value);
  Rng rng(29);
  std::uniform_real_distribution<double> exponent(-16.0, 8.0);
  for (int i = 0; i < 500000; ++i) {
    const float value = static_cast<float>(std::pow(10.0, exponent(rng)));
    check(value);
    check(-value);
  }
  for (int e = -20; e <= 12; ++e) {
    value = static_cast<float>(std::pow(10.0, e));
    for (int step = 0; step < 50; ++step) value = std::nextafter(value, 0.0f);
    for (int step = 0; step < 100; ++step, value = std::nextafter(value, INFINITY)) check(value);
  }
  for (float special : {0.0f, -0.0f, 1.0f, 0.5f, 1e-30f, 3e38f, INFINITY, -INFINITY, NAN}) {
    const double fast = LibsvmValue(special), slow = PrintfValue(special);
    EXPECT_TRUE(std::memcmp(&fast, &slow, sizeof(double)) == 0 ||
                (std::isnan(fast) && std::isnan(slow)))
        << special;
  }
  EXPECT_EQ(differing, 0) << "of " << checked;
}

}  // namespace
}  // namespace cylhon
