// cylhon import refuses bad or mismatched inputs with one message naming the file, and leaves
// nothing behind (detect/import.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "detect/import.h"
#include "support/synthetic_capture.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

class ImportBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<testing::TempDir>("import_bad");
    kinects_ = testing::SceneKinects(2);
    const SyntheticScene scene = testing::PeopleAndBoxes({{0.0, 0.0}}, {});
    for (int k = 0; k < 2; ++k) {
      for (int f = 0; f < 3; ++f) {
        const std::string path =
            dir_->File("k" + std::to_string(k + 1) + "_" + std::to_string(f) + ".pcd");
        testing::WriteCapturePcd(path, scene, kinects_, k);
        pcd_[k].push_back(path);
      }
    }
    calibration_ = dir_->File("platform.yml");
    WriteCalibration(calibration_, kinects_);
    out_ = dir_->File("recording");
  }

  // Import must throw a message containing `names` and leave neither the folder nor a temporary
  // one.
  void ExpectRefused(const ImportInputs& inputs, const std::string& names) {
    try {
      ImportRecording(inputs, out_);
      ADD_FAILURE() << "accepted; expected a message naming " << names;
    } catch (const Error& error) {
      EXPECT_NE(std::string(error.what()).find(names), std::string::npos) << error.what();
      EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos) << error.what();
    }
    EXPECT_FALSE(fs::exists(out_));
    for (const auto& entry : fs::directory_iterator(dir_->path())) {
      EXPECT_EQ(entry.path().filename().string().find("recording"), std::string::npos)
          << entry.path();
    }
  }

  ImportInputs TwoKinects() const {
    ImportInputs inputs;
    inputs.kinect_files = {pcd_[0], pcd_[1]};
    inputs.calibration_path = calibration_;
    return inputs;
  }

  std::unique_ptr<testing::TempDir> dir_;
  Calibration kinects_;
  std::vector<std::string> pcd_[2];
  std::string calibration_;
  std::string out_;
};

TEST_F(ImportBadInput, TheGoodInputIsAccepted) {
  EXPECT_EQ(ImportRecording(TwoKinects(), out_).frames, 3);
  EXPECT_TRUE(fs::exists(out_ + "/recording.ini"));
}

TEST_F(ImportBadInput, FrameCountsThatDifferBetweenKinects) {
  ImportInputs inputs = TwoKinects();
  inputs.kinect_files[1].pop_back();
  ExpectRefused(inputs, pcd_[1][1] + ": --kinect2 has 2 frames but --kinect1 has 3");
}

TEST_F(ImportBadInput, AnUnreadableFile) {
  ImportInputs inputs = TwoKinects();
  std::ofstream(pcd_[1][2]) << "not a point cloud\n";
  ExpectRefused(inputs, pcd_[1][2]);
  inputs = TwoKinects();
  inputs.kinect_files[0][1] = dir_->File("missing.pcd");
  ExpectRefused(inputs, dir_->File("missing.pcd"));
}

TEST_F(ImportBadInput, AFileOfAnotherType) {
  ImportInputs inputs = TwoKinects();
  inputs.kinect_files[0][0] = calibration_;
  ExpectRefused(inputs, calibration_ + ": not an .oni or .pcd file");
}

TEST_F(ImportBadInput, ACalibrationWithAnotherKinectCount) {
  ImportInputs inputs = TwoKinects();
  inputs.kinect_files.pop_back();
  ExpectRefused(inputs, calibration_);
}

TEST_F(ImportBadInput, ACalibrationOfAnotherImageSize) {
  Calibration other = kinects_;
  other.kinects[1].intrinsics.width = 320;
  other.kinects[1].intrinsics.height = 240;
  WriteCalibration(calibration_, other);
  ExpectRefused(TwoKinects(), calibration_ + ": kinect2 is 320x240");
}

TEST_F(ImportBadInput, NoCalibrationOrTheFloorEstimateForSeveralKinects) {
  ImportInputs inputs = TwoKinects();
  inputs.calibration_path.clear();
  ExpectRefused(inputs, "--calibration");
  inputs.estimate_floor = true;
  ExpectRefused(inputs, "--estimate-floor is for one Kinect");
}

TEST_F(ImportBadInput, AnExistingOutputFolderIsLeftAlone) {
  fs::create_directories(out_);
  std::ofstream(out_ + "/mine.txt") << "keep\n";
  EXPECT_THROW(ImportRecording(TwoKinects(), out_), Error);
  EXPECT_EQ(testing::ReadBytes(out_ + "/mine.txt"), "keep\n");
}

}  // namespace
}  // namespace cylhon
