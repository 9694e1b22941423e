// The whole pipeline through the real CLI on the `tiny` dataset (seconds): simulate -> calibrate ->
// reconstruct -> describe -> train -> evaluate -> info. Uses the Sweet Home 3D asset cache when it is
// there (scripts/fetch_assets.sh) and the simulator's generated stand-in meshes otherwise.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "io/calibration_file.h"
#include "io/recording.h"
#include "io/stores.h"
#include "sim/assets.h"
#include "support/cylhon_command.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

using testing::Cylhon;

class Pipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("pipeline");
    const bool have_assets = fs::exists(DefaultAssetCache());
    assets_ = std::string(" --set dataset.generated_assets=") + (have_assets ? "false" : "true");
    recording_ = dir_->File("tiny");
    Cylhon("simulate --quiet --config " + std::string(CYLHON_SOURCE_DIR) + "/configs/datasets/tiny.ini" +
        assets_ + " --out " + recording_);
  }
  static void TearDownTestSuite() { delete dir_; }
  static testing::TempDir* dir_;
  static std::string assets_;
  static std::string recording_;
};
testing::TempDir* Pipeline::dir_ = nullptr;
std::string Pipeline::assets_;
std::string Pipeline::recording_;

TEST_F(Pipeline, RunsEndToEndAndEveryFrameYieldsItsSubject) {
  ASSERT_TRUE(fs::exists(recording_ + "/recording.ini"));
  EXPECT_NE(Cylhon("info " + recording_).find("recording, 3 Kinects"), std::string::npos);

  const std::string report = Cylhon("calibrate --recording " + recording_ + " --out " + recording_ + "/calibration.yml");
  ASSERT_TRUE(fs::exists(recording_ + "/calibration.yml")) << report;

  const std::string candidates = dir_->File("candidates.h5");
  Cylhon("reconstruct --quiet --recording " + recording_ + " --out " + candidates);
  const CandidateSet set = ReadCandidates(candidates);
  // The goal: every labelled frame yields exactly one candidate matched to its subject (>= 98 %).
  const auto labels = ReadLabels(recording_ + "/labels.csv");
  std::map<std::string, std::string> subject_of;
  for (const auto& label : labels) subject_of[label.SampleId()] = label.subject;
  std::map<std::string, int> matched;
  for (const auto& candidate : set.candidates) {
    if (candidate.view == -1 && candidate.label != -1 && candidate.subject == subject_of[candidate.sample_id]) {
      ++matched[candidate.sample_id];
    }
  }
  int exactly_one = 0;
  for (const auto& [sample, subject] : subject_of) exactly_one += matched[sample] == 1;
  EXPECT_GE(exactly_one, static_cast<int>(0.98 * subject_of.size())) << exactly_one << " of " << subject_of.size();
  // `cylhon info` reports the same count from the store and the recording's labels.csv.
  EXPECT_NE(Cylhon("info " + candidates)
                .find("labelled frames with one matched candidate per label: " + std::to_string(exactly_one) +
                      " of " + std::to_string(subject_of.size())),
            std::string::npos);

  const std::string descriptors = dir_->File("descriptors.h5");
  Cylhon("describe --quiet --candidates " + candidates + " --out " + descriptors);
  const DescriptorSet rows = ReadDescriptors(descriptors);
  EXPECT_EQ(rows.dimension, 2560);
  EXPECT_GT(rows.rows(), 0u);
  EXPECT_NE(Cylhon("info " + descriptors).find("descriptors store"), std::string::npos);

  // Train and evaluate run on the same tiny store here: this checks the plumbing, not accuracy.
  const std::string model = dir_->File("model.svm");
  Cylhon("train --quiet --descriptors " + descriptors + " --set svm.grid_search=false --out " + model);
  ASSERT_TRUE(fs::exists(model));
  const std::string scores = dir_->File("scores.h5");
  const std::string evaluation = Cylhon("evaluate --quiet --model " + model + " --descriptors " + descriptors + " --out " + scores);
  EXPECT_NE(evaluation.find("AUC"), std::string::npos) << evaluation;
  EXPECT_TRUE(fs::exists(scores));
}

// The calibration study's baseline (configs/sweeps/calibration.ini): calibrate.refine = false
// writes the initial calibration as it is, and says so.
TEST_F(Pipeline, CalibrateWithoutRefinementWritesTheInitialCalibration) {
  const std::string out = dir_->File("unrefined.yml");
  const std::string report = Cylhon("calibrate --recording " + recording_ + " --set calibrate.refine=false --out " + out);
  EXPECT_NE(report.find("refine = false: wrote the initial calibration"), std::string::npos) << report;
  const Calibration initial = ReadCalibration(recording_ + "/calibration_initial.yml");
  const Calibration written = ReadCalibration(out);
  ASSERT_EQ(written.kinects.size(), initial.kinects.size());
  for (size_t i = 0; i < initial.kinects.size(); ++i) {
    EXPECT_TRUE(written.kinects[i].world_from_kinect.ToMatrix().isApprox(
        initial.kinects[i].world_from_kinect.ToMatrix(), 1e-12))
        << "Kinect " << i + 1;
  }
  EXPECT_NE(written.provenance.find("not refined"), std::string::npos) << written.provenance;
}

TEST_F(Pipeline, ShardedDescribeMergesToTheSingleRunBytes) {
  const std::string candidates = dir_->File("candidates_for_shards.h5");
  Cylhon("reconstruct --quiet --recording " + recording_ + " --out " + candidates);
  Cylhon("describe --quiet --candidates " + candidates + " --out " + dir_->File("whole.h5"));
  Cylhon("describe --quiet --candidates " + candidates + " --shard 1/2 --out " + dir_->File("part1.h5"));
  Cylhon("describe --quiet --candidates " + candidates + " --shard 2/2 --out " + dir_->File("part2.h5"));
  Cylhon("merge --out " + dir_->File("merged.h5") + " " + dir_->File("part1.h5") + " " + dir_->File("part2.h5"));
  std::string output;
  EXPECT_EQ(testing::RunCommand("cmp " + dir_->File("whole.h5") + " " + dir_->File("merged.h5"), &output), 0) << output;
}

TEST_F(Pipeline, StagesSkipOutputsWhoseInputsAndOptionsAreUnchanged) {
  const std::string candidates = dir_->File("candidates_resume.h5");
  const std::string descriptors = dir_->File("descriptors_resume.h5");
  Cylhon("reconstruct --quiet --recording " + recording_ + " --out " + candidates);
  Cylhon("describe --candidates " + candidates + " --out " + descriptors);
  const auto written = fs::last_write_time(descriptors);
  EXPECT_NE(Cylhon("describe --candidates " + candidates + " --out " + descriptors).find("up to date"), std::string::npos);
  EXPECT_EQ(fs::last_write_time(descriptors), written);
  EXPECT_NE(Cylhon("reconstruct --recording " + recording_ + " --out " + candidates).find("up to date"), std::string::npos);
  // A changed option is not up to date: the store is rewritten with the new option.
  EXPECT_EQ(Cylhon("describe --candidates " + candidates + " --set descriptor.hypotheses=8 --out " + descriptors)
                .find("up to date"),
            std::string::npos);
  EXPECT_NE(ReadDescriptors(descriptors).attributes.at("descriptor.hypotheses"), "4");
}

}  // namespace
}  // namespace cylhon
