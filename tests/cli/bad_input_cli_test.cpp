// Bad input through the real CLI: `cylhon info` on broken stores and recording folders,
// `cylhon describe` / `reconstruct` on broken inputs, configs with unknown or out-of-range keys,
// `cylhon evaluate` on descriptors made with other options than the model's. Each must exit 1 with one line on stderr that
// names the bad file, and must not create its output file. Inputs are made here: a small simulated
// recording (generated assets, one frame per capture) and files broken from it.
#include <hdf5.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/temp_dir.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

std::string Cylhon() { return CYLHON_BINARY; }

/// Runs `arguments`; returns the exit status, `stderr_text` gets stderr only (stdout discarded).
int RunStderr(const std::string& arguments, std::string* stderr_text) {
  return testing::RunCommand("{ " + Cylhon() + " " + arguments + " --quiet 2>&1 >/dev/null; }",
                             stderr_text);
}

/// Exit 1, exactly one line on stderr, and that line names `file` (its file name at least).
void ExpectRefused(const std::string& arguments, const fs::path& file) {
  std::string err;
  const int status = RunStderr(arguments, &err);
  EXPECT_EQ(status, 1) << arguments << "\n" << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line expected:\n" << err;
  EXPECT_NE(err.find(file.filename().string()), std::string::npos)
      << "stderr does not name " << file << ":\n" << err;
}

/// Exit 1, exactly one line on stderr (after `warnings` warning lines), and it contains every one
/// of `texts`.
void ExpectRefusedSaying(const std::string& arguments, const std::vector<std::string>& texts,
                         int warnings = 0) {
  std::string err;
  const int status = RunStderr(arguments, &err);
  EXPECT_EQ(status, 1) << arguments << "\n" << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1 + warnings) << "one line expected:\n" << err;
  for (const std::string& text : texts) {
    EXPECT_NE(err.find(text), std::string::npos) << "stderr does not say '" << text << "':\n" << err;
  }
}

void Truncate(const fs::path& path, double fraction) {
  fs::resize_file(path, uintmax_t(double(fs::file_size(path)) * fraction));
}

class BadInputCli : public ::testing::Test {
 protected:
  // One small recording and its candidates for the whole suite (~10 s).
  static void SetUpTestSuite() {
    root_ = new testing::TempDir("bad_input_cli");
    recording_ = root_->path() / "recording";
    candidates_ = root_->path() / "candidates.h5";
    std::string output;
    const std::string simulate =
        Cylhon() + " simulate --config " + std::string(CYLHON_SOURCE_DIR) +
        "/configs/datasets/tiny.ini --set dataset.generated_assets=true "
        "--set dataset.human_captures=1 --set dataset.object_captures=1 "
        "--set dataset.frames_per_session=1 --set calibration_target.enabled=false --out " +
        recording_.string() + " --quiet";
    simulate_status_ = testing::RunCommand(simulate, &output);
    simulate_output_ = output;
    if (simulate_status_ == 0) {
      reconstruct_status_ = testing::RunCommand(Cylhon() + " reconstruct --recording " +
                                                    recording_.string() + " --out " +
                                                    candidates_.string() + " --quiet",
                                                &output);
      simulate_output_ += output;
    }
  }
  static void TearDownTestSuite() {
    delete root_;
    root_ = nullptr;
  }
  void SetUp() override {
    ASSERT_EQ(simulate_status_, 0) << "simulate failed:\n" << simulate_output_;
    ASSERT_EQ(reconstruct_status_, 0) << "reconstruct failed:\n" << simulate_output_;
  }
  /// A fresh copy of the good recording to break.
  fs::path CopyRecording(const std::string& name) const {
    const fs::path copy = root_->path() / name;
    fs::remove_all(copy);
    fs::copy(recording_, copy, fs::copy_options::recursive);
    return copy;
  }
  fs::path First(const fs::path& dir, const std::string& suffix) const {
    std::vector<fs::path> found;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        found.push_back(entry.path());
    }
    std::sort(found.begin(), found.end());
    return found.empty() ? fs::path() : found.front();
  }
  fs::path File(const std::string& name) const { return root_->path() / name; }

  static testing::TempDir* root_;
  static fs::path recording_, candidates_;
  static int simulate_status_, reconstruct_status_;
  static std::string simulate_output_;
};

testing::TempDir* BadInputCli::root_ = nullptr;
fs::path BadInputCli::recording_, BadInputCli::candidates_;
int BadInputCli::simulate_status_ = -1, BadInputCli::reconstruct_status_ = -1;
std::string BadInputCli::simulate_output_;

TEST_F(BadInputCli, GoodInputsAreAccepted) {
  // The baseline the other tests break: info accepts the recording and the store.
  std::string err;
  EXPECT_EQ(RunStderr("info " + recording_.string(), &err), 0) << err;
  EXPECT_EQ(RunStderr("info " + candidates_.string(), &err), 0) << err;
}

TEST_F(BadInputCli, InfoRefusesGarbageH5) {
  const fs::path garbage = File("garbage.h5");
  std::ofstream(garbage, std::ios::binary) << std::string(4096, '\x5a') << "not an HDF5 file";
  ExpectRefused("info " + garbage.string(), garbage);
  const fs::path empty = File("empty.h5");
  std::ofstream(empty, std::ios::binary).close();
  ExpectRefused("info " + empty.string(), empty);
}

TEST_F(BadInputCli, InfoRefusesTruncatedStore) {
  for (const double fraction : {0.5, 0.9}) {
    const fs::path truncated = File("truncated_" + std::to_string(int(fraction * 100)) + ".h5");
    fs::copy_file(candidates_, truncated, fs::copy_options::overwrite_existing);
    Truncate(truncated, fraction);
    ExpectRefused("info " + truncated.string(), truncated);
  }
}

TEST_F(BadInputCli, InfoRefusesAnHdf5FileThatIsNotAStore) {
  const fs::path plain = File("plain.h5");
  const hid_t file = H5Fcreate(plain.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  H5Fclose(file);
  ExpectRefused("info " + plain.string(), plain);
}

TEST_F(BadInputCli, InfoRefusesRecordingWithMissingKinectFile) {
  const fs::path dir = CopyRecording("missing_kinect");
  const fs::path oni = First(dir, "kinect2.oni");
  ASSERT_FALSE(oni.empty());
  fs::remove(oni);
  std::string err;
  EXPECT_EQ(RunStderr("info " + dir.string(), &err), 1) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  // The one stderr line names the folder; the missing file is listed on stdout.
  EXPECT_NE(err.find(dir.filename().string()), std::string::npos) << err;
  std::string all;
  testing::RunCommand(Cylhon() + " info " + dir.string(), &all);
  EXPECT_NE(all.find(oni.string()), std::string::npos) << all;
}

TEST_F(BadInputCli, InfoRefusesCalibrationWithTheWrongKinectCount) {
  const fs::path dir = CopyRecording("wrong_count");
  const fs::path calibration = dir / "calibration_initial.yml";
  // Drop node kinect3 (OpenCV YAML: top-level keys at column 0).
  std::ifstream in(calibration);
  std::string line, kept;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ') skipping = line.rfind("kinect3", 0) == 0;
    if (!skipping) kept += line + "\n";
  }
  in.close();
  ASSERT_NE(kept.find("kinect2"), std::string::npos) << kept;
  std::ofstream(calibration) << kept;
  ExpectRefused("info " + dir.string(), calibration);
  // reconstruct with that calibration refuses too, writing nothing.
  const fs::path out = File("wrong_count_candidates.h5");
  ExpectRefused("reconstruct --recording " + dir.string() + " --calibration " +
                    calibration.string() + " --out " + out.string(),
                calibration);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(BadInputCli, ReconstructRefusesTruncatedOni) {
  const fs::path dir = CopyRecording("truncated_oni");
  const fs::path oni = First(dir, "kinect1.oni");
  ASSERT_FALSE(oni.empty());
  Truncate(oni, 0.6);
  const fs::path out = File("truncated_oni_candidates.h5");
  ExpectRefused("reconstruct --recording " + dir.string() + " --out " + out.string(), oni);
  EXPECT_FALSE(fs::exists(out));
}

// `cylhon info DIR` parses every ONI and decodes its depth frames, as ReadOni does first.
TEST_F(BadInputCli, InfoRefusesRecordingWithTruncatedOni) {
  const fs::path dir = CopyRecording("info_truncated_oni");
  const fs::path oni = First(dir, "kinect1.oni");
  ASSERT_FALSE(oni.empty());
  Truncate(oni, 0.6);
  ExpectRefused("info " + dir.string(), oni);
}

TEST_F(BadInputCli, DescribeRefusesBadCandidatesAndWritesNothing) {
  const fs::path garbage = File("garbage_candidates.h5");
  std::ofstream(garbage, std::ios::binary) << std::string(2048, '\x01');
  const fs::path out = File("descriptors_from_garbage.h5");
  ExpectRefused("describe --candidates " + garbage.string() + " --out " + out.string(), garbage);
  EXPECT_FALSE(fs::exists(out));

  const fs::path truncated = File("truncated_candidates.h5");
  fs::copy_file(candidates_, truncated, fs::copy_options::overwrite_existing);
  Truncate(truncated, 0.5);
  const fs::path out2 = File("descriptors_from_truncated.h5");
  ExpectRefused("describe --candidates " + truncated.string() + " --out " + out2.string(), truncated);
  EXPECT_FALSE(fs::exists(out2));

  const fs::path missing = File("no_such_candidates.h5");
  ExpectRefused("describe --candidates " + missing.string() + " --out " + out.string(), missing);
  EXPECT_FALSE(fs::exists(out));
}

// describe --baseline: an unknown baseline, a shard and [scan_negatives] are refused in one line
// (exit 2, a usage error), nothing written.
TEST_F(BadInputCli, DescribeRefusesAnUnknownBaselineAndWhatOnlyTheCylinderHas) {
  const fs::path out = File("baseline_descriptors.h5");
  const std::string describe =
      "describe --candidates " + candidates_.string() + " --out " + out.string() + " --baseline ";
  for (const auto& [arguments, expected] : std::vector<std::pair<std::string, std::string>>{
           {describe + "sift", "--baseline 'sift' is not one of esf, vfh"},
           {describe + "esf --shard 1/2", "--baseline does not shard"},
           {describe + "vfh --set scan_negatives.per_human=2", "[scan_negatives] per_human"}}) {
    std::string err;
    EXPECT_EQ(RunStderr(arguments, &err), 2) << arguments << "\n" << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line expected:\n" << err;
    EXPECT_NE(err.find(expected), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(BadInputCli, ConfigWithUnknownWrongTypeOrOutOfRangeKeysIsRefused) {
  const fs::path out = File("descriptors_from_bad_config.h5");
  const std::string describe = "describe --candidates " + candidates_.string() + " --out " + out.string();
  const fs::path typo = File("typo.ini");
  std::ofstream(typo) << "[descriptor]\nradial_cut = 5\n";
  ExpectRefusedSaying(describe + " --config " + typo.string(), {"typo.ini:2", "radial_cut", "radial_cuts"});
  const fs::path section = File("section.ini");
  std::ofstream(section) << "[descriptors]\nradial_cuts = 5\n";
  ExpectRefusedSaying(describe + " --config " + section.string(), {"section.ini", "[descriptors]"});
  ExpectRefusedSaying(describe + " --set descriptor.radial_cuts=five", {"[descriptor] radial_cuts", "five"});
  ExpectRefusedSaying(describe + " --set descriptor.radial_cuts=0", {"[descriptor] radial_cuts", "out of range"});
  ExpectRefusedSaying(describe + " --set descriptor.height_m=nan", {"[descriptor] height_m", "nan"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(BadInputCli, EvaluateRefusesDescriptorsOfAnotherLayoutThanTheModel) {
  const fs::path same = File("descriptors_default.h5"), other = File("descriptors_radial4.h5");
  const fs::path tiny = File("descriptors_1x1.h5");
  std::string err;
  const std::string describe = "describe --candidates " + candidates_.string();
  ASSERT_EQ(RunStderr(describe + " --out " + same.string(), &err), 0) << err;
  ASSERT_EQ(RunStderr(describe + " --set descriptor.radial_cuts=4 --out " + other.string(), &err), 0) << err;
  ASSERT_EQ(RunStderr(describe + " --set descriptor.radial_cuts=1 --set descriptor.azimuth_cuts=1 --out " +
                          tiny.string(), &err),
            0)
      << err;
  const fs::path model = File("model.svm");
  ASSERT_EQ(RunStderr("train --descriptors " + same.string() + " --set svm.grid_search=false --out " +
                          model.string(), &err),
            0)
      << err;
  ASSERT_TRUE(fs::exists(model.string() + ".descriptors"));
  EXPECT_EQ(RunStderr("info " + model.string(), &err), 0) << err;  // info reads the model and its layout

  const fs::path scores = File("scores_layout.h5");
  const std::string evaluate = "evaluate --model " + model.string() + " --out " + scores.string();
  EXPECT_EQ(RunStderr(evaluate + " --descriptors " + same.string(), &err), 0) << err;  // the control
  fs::remove(scores);
  ExpectRefusedSaying(evaluate + " --descriptors " + other.string(),
                      {"descriptors_radial4.h5", "descriptor.radial_cuts is 4", "trained on 5"});
  EXPECT_FALSE(fs::exists(scores));
  // The first layout option that differs is named, not just the dimension that follows from it.
  ExpectRefusedSaying(evaluate + " --descriptors " + tiny.string(),
                      {"descriptors_1x1.h5", "descriptor.azimuth_cuts is 1 but the model was trained on 8"});

  // A model without its layout file (e.g. from svm-train): only the dimension can be checked.
  const fs::path bare = File("bare.svm");
  fs::copy_file(model, bare, fs::copy_options::overwrite_existing);
  ExpectRefusedSaying("evaluate --model " + bare.string() + " --out " + scores.string() + " --descriptors " +
                          tiny.string(),
                      {"descriptors_1x1.h5", "dimension 64", "bare.svm uses feature"}, /*warnings=*/1);
  EXPECT_FALSE(fs::exists(scores));

  // A broken layout file is named.
  std::ofstream(model.string() + ".descriptors") << "dimension = 2560\nthis line is not an assignment\n";
  ExpectRefusedSaying(evaluate + " --descriptors " + same.string(), {"model.svm.descriptors:2"});
  EXPECT_FALSE(fs::exists(scores));
}

TEST_F(BadInputCli, InfoReadsEachSingleInputFileAndRefusesBrokenOnes) {
  std::string err;
  // Good files: the recording's own, and a config and a model made here.
  const fs::path oni = First(recording_, "kinect1.oni");
  ASSERT_FALSE(oni.empty());
  const fs::path calibration = recording_ / "calibration_initial.yml";
  const fs::path config = File("good.ini");
  std::ofstream(config) << "[descriptor]\nradial_cuts = 4\n";
  for (const fs::path& good : {oni, calibration, config}) {
    EXPECT_EQ(RunStderr("info " + good.string(), &err), 0) << good << "\n" << err;
  }
  const fs::path pcd = First(recording_, ".pcd");
  ASSERT_FALSE(pcd.empty()) << "the tiny dataset writes PCD files";
  EXPECT_EQ(RunStderr("info " + pcd.string(), &err), 0) << pcd << "\n" << err;

  // The same kinds broken.
  const fs::path cut_oni = File("cut.oni");
  fs::copy_file(oni, cut_oni, fs::copy_options::overwrite_existing);
  Truncate(cut_oni, 0.6);
  ExpectRefused("info " + cut_oni.string(), cut_oni);
  const fs::path garbage_pcd = File("garbage.pcd");
  std::ofstream(garbage_pcd) << "# .PCD v0.7\nFIELDS x y z\nSIZE 4 4\nthis is not a cloud\n";
  ExpectRefused("info " + garbage_pcd.string(), garbage_pcd);
  const fs::path skewed = File("skewed.yml");
  std::string yaml = testing::ReadBytes(calibration.string());
  // kinect1's pose "data: [ r00, r01, ..." with r00 replaced by 2.5: a non-orthonormal rotation.
  const size_t pose = yaml.find("world_from_kinect");
  ASSERT_NE(pose, std::string::npos);
  const size_t first = yaml.find_first_not_of(' ', yaml.find("data: [", pose) + 7);
  ASSERT_NE(first, std::string::npos);
  yaml.replace(first, yaml.find(',', first) - first, "2.5");
  std::ofstream(skewed) << yaml;
  ExpectRefusedSaying("info " + skewed.string(), {"skewed.yml", "kinect1.world_from_kinect", "not a rotation"});
  const fs::path typo = File("typo_info.ini");
  std::ofstream(typo) << "[descriptor]\nradial_cutz = 4\n";
  ExpectRefusedSaying("info " + typo.string(), {"typo_info.ini:2", "radial_cutz"});
  const fs::path junk_model = File("junk.svm");
  std::ofstream(junk_model) << "not a model\n";
  ExpectRefused("info " + junk_model.string(), junk_model);
}

}  // namespace
}  // namespace cylhon
