// `cylhon detect` without --model: the shipped model for the recording's Kinect
// count — spc.svm.xz (single views) for one Kinect, cpc.svm.xz (complete clouds) for more — read
// from $CYLHON_MODELS_DIR, compressed as models/ ships them; and the one-line error naming the
// expected file when it is absent. The models are tiny ones trained here by cylhon train on a
// labelled two-Kinect recording of analytic scenes (tests/support/synthetic_capture.h), so the
// test does not depend on the committed models. Seconds.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "support/cylhon_command.h"
#include "support/synthetic_capture.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

using testing::Cylhon;

// Two people and a box, then two people: the recordings detect runs on.
const std::vector<testing::LabelledScene> kScenes = {
    {{{0.2, -0.7}, {0.0, 0.6}}, {{-0.9, 0.0}}},
    {{{-0.3, -0.5}, {0.4, 0.3}}, {}},
};

class DefaultModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("default_model");
    // Training: one person and one box per frame at varied places, seen by two Kinects.
    const std::vector<testing::LabelledScene> training = testing::OnePersonOneBoxTrainingScenes();
    const std::string labelled = dir_->File("labelled");
    testing::WriteLabelledRecording(labelled, training, testing::SceneKinects(2));
    const std::string candidates = dir_->File("train_candidates.h5");
    Cylhon("reconstruct --quiet --recording " + labelled + " --out " + candidates);
    // As scripts/reproduce.sh makes them: cpc on the complete clouds, spc on the single views;
    // C = 512 as in own_recording_test (at gamma = 1/D the small L1-normalised entries need it).
    models_ = dir_->File("models");
    fs::create_directories(models_);
    for (const std::string kind : {"cpc", "spc"}) {
      const std::string views = kind == "cpc" ? "cpc" : "single";
      const std::string descriptors = dir_->File(kind + "_descriptors.h5");
      Cylhon("describe --quiet --set descriptor.views=" + views + " --candidates " + candidates +
             " --out " + descriptors);
      Cylhon("train --quiet --set svm.grid_search=false --set svm.c=512 --descriptors " +
             descriptors + " --out " + models_ + "/" + kind + ".svm");
      // Compressed like the shipped ones: KIND.svm.xz beside KIND.svm.descriptors.
      EXPECT_EQ(std::system(("xz --threads=1 " + models_ + "/" + kind + ".svm").c_str()), 0);
    }
    one_kinect_ = dir_->File("one_kinect");
    testing::WriteLabelledRecording(one_kinect_, kScenes, testing::SceneKinects(1));
    two_kinects_ = dir_->File("two_kinects");
    testing::WriteLabelledRecording(two_kinects_, kScenes, testing::SceneKinects(2));
  }
  static void TearDownTestSuite() { delete dir_; }

  static testing::TempDir* dir_;
  static std::string models_, one_kinect_, two_kinects_;
};
testing::TempDir* DefaultModel::dir_ = nullptr;
std::string DefaultModel::models_, DefaultModel::one_kinect_, DefaultModel::two_kinects_;

TEST_F(DefaultModel, PicksTheShippedModelByTheRecordingsKinectCount) {
  ASSERT_TRUE(fs::exists(models_ + "/spc.svm.xz"));
  ASSERT_TRUE(fs::exists(models_ + "/cpc.svm.descriptors"));
  ASSERT_FALSE(fs::exists(models_ + "/cpc.svm"));
  const std::string environment = "CYLHON_MODELS_DIR=" + models_;
  struct Case {
    std::string recording, chosen, other;
  };
  for (const Case& test : {Case{one_kinect_, "spc", "cpc"}, Case{two_kinects_, "cpc", "spc"}}) {
    const std::string by_default = test.recording + "_default.csv";
    const std::string log =
        Cylhon("detect --recording " + test.recording + " --out " + by_default, 0, environment);
    EXPECT_NE(log.find(models_ + "/" + test.chosen + ".svm.xz"), std::string::npos) << log;
    // The same detections as naming the chosen model; not those of the other one.
    const std::string chosen = test.recording + "_chosen.csv";
    const std::string other = test.recording + "_other.csv";
    Cylhon("detect --quiet --recording " + test.recording + " --model " + models_ + "/" +
           test.chosen + ".svm.xz --out " + chosen);
    Cylhon("detect --quiet --recording " + test.recording + " --model " + models_ + "/" +
           test.other + ".svm.xz --out " + other);
    const std::string detections = testing::ReadBytes(by_default);
    EXPECT_NE(detections.find('\n'), std::string::npos) << by_default;
    EXPECT_EQ(detections, testing::ReadBytes(chosen)) << test.recording;
    EXPECT_NE(detections, testing::ReadBytes(other))
        << test.recording << ": the two models give the same bytes, so the choice is not seen";
    std::printf("%s, default model %s:\n%s", test.recording.c_str(), test.chosen.c_str(),
                detections.c_str());
  }
}

TEST_F(DefaultModel, AnAbsentModelIsOneLineNamingTheExpectedFile) {
  const std::string empty = dir_->File("no_models");
  fs::create_directories(empty);
  const std::string out = dir_->File("absent.csv");
  for (const auto& [recording, file] : {std::pair{one_kinect_, std::string("spc.svm.xz")},
                                        std::pair{two_kinects_, std::string("cpc.svm.xz")}}) {
    const std::string message = Cylhon("detect --quiet --recording " + recording + " --out " + out,
                                       1, "CYLHON_MODELS_DIR=" + empty);
    EXPECT_EQ(message.rfind("error: " + empty + "/" + file + ": no shipped ", 0), 0u) << message;
    EXPECT_NE(message.find("make reproduce"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), message.size() - 1) << message;  // one line
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(DefaultModel, HelpSaysWhatTheDefaultIs) {
  const std::string help = Cylhon("detect --help");
  for (const std::string word : {"spc.svm.xz", "cpc.svm.xz", "CYLHON_MODELS_DIR", "Kinect count"}) {
    EXPECT_NE(help.find(word), std::string::npos) << word << "\n" << help;
  }
}

}  // namespace
}  // namespace cylhon
