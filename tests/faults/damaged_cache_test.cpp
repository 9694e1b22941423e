// Damaged caches: a stage output that a rerun would skip (candidates.h5, descriptors.h5) and the
// experiment caches (a descriptor store, a libsvm model) are truncated, bit-flipped, or replaced by
// one made with other options. Each is detected before use, named in a warning, and recomputed to
// the clean bytes; the damaged entry is never used (no "up to date", the same scores as a clean
// run).
#include <gtest/gtest.h>

#include <fstream>

#include "core/log.h"
#include "faults/experiment_caches.h"
#include "faults/fault_support.h"

namespace cylhon::faults {
namespace {

const std::vector<std::string>& Damages() {
  static const std::vector<std::string> damages = {"truncated", "bitflip", "other_options"};
  return damages;
}

void Overwrite(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// Cut to 60 % (a lost node) or one bit flipped in the middle (a bad disk).
void Damage(const std::string& path, const std::string& damage) {
  std::string bytes = testing::ReadBytes(path);
  ASSERT_GT(bytes.size(), 16u) << path;
  if (damage == "truncated") bytes.resize(bytes.size() * 6 / 10);
  if (damage == "bitflip") bytes[bytes.size() / 2] ^= 0x10;
  Overwrite(path, bytes);
}

class DamagedStageOutput : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(DamagedStageOutput, IsNamedInAWarningAndRecomputedToTheCleanBytes) {
  const auto& [stage, damage] = GetParam();
  const Baseline& clean = CleanRun();
  const std::string name = stage == "reconstruct" ? "candidates.h5" : "descriptors.h5";
  const std::string dir = testing::ProgramTempDir("damaged") + "/" + stage + "_" + damage;
  std::filesystem::create_directories(dir);
  const std::string output = dir + "/" + name;
  if (damage == "other_options") {  // the same stage's output for another seed (other inputs_hash)
    const RunResult other = RunCylhon(clean.Command(stage, dir) + " --seed 7", dir + "/other");
    ASSERT_EQ(other.exit_code, 0) << other.err;
    ASSERT_FALSE(testing::ReadBytes(output) == clean.Outputs(stage).at(name));
  } else {
    std::filesystem::copy_file(clean.Path(name), output);
    Damage(output, damage);
  }

  const RunResult rerun = RunCylhon(clean.Command(stage, dir), dir + "/rerun");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.err.find(output + ": "), std::string::npos) << "names the file: " << rerun.err;
  EXPECT_NE(rerun.err.find("recomputed"), std::string::npos) << rerun.err;
  EXPECT_EQ(rerun.err.find("up to date"), std::string::npos)
      << "the damaged file was used: " << rerun.err;
  EXPECT_TRUE(testing::ReadBytes(output) == clean.Outputs(stage).at(name)) << output;
  std::printf("damaged %s (%s): detected: %s", name.c_str(), damage.c_str(), rerun.err.c_str());
}

INSTANTIATE_TEST_SUITE_P(SkippedOutputs, DamagedStageOutput,
                         ::testing::Combine(::testing::Values("reconstruct", "describe"),
                                            ::testing::ValuesIn(Damages())),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param);
                         });

class DamagedExperimentCache
    : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(DamagedExperimentCache, IsNamedInAWarningAndRecomputedNeverUsed) {
  const auto& [entry, damage] = GetParam();
  InitLogging(false);
  const std::string work = testing::ProgramTempDir("damaged_cache") + "/" + entry + "_" + damage;
  PrepareWorkDir(work);
  const ExperimentSetup setup = CacheSetup(work);
  const std::string clean_scores = RunThroughCaches(setup);
  const std::string path = entry == "descriptors" ? OnlyEntry(work + "/descriptors", ".h5")
                                                  : OnlyEntry(work + "/models", ".svm");
  ASSERT_FALSE(path.empty()) << "one " << entry << " cache entry expected in " << work;
  const std::string clean_bytes = testing::ReadBytes(path);

  if (damage ==
      "other_options") {  // the entry of other options, copied over this one (record and all)
    const std::string other_work = work + "_other";
    PrepareWorkDir(other_work);
    ExperimentSetup other = CacheSetup(other_work);
    if (entry == "descriptors") other.descriptor.hypotheses = 8;
    if (entry == "model") other.svm.c = setup.svm.c * 4;
    RunThroughCaches(other);
    const std::string other_path = entry == "descriptors"
                                       ? OnlyEntry(other_work + "/descriptors", ".h5")
                                       : OnlyEntry(other_work + "/models", ".svm");
    ASSERT_FALSE(other_path.empty());
    std::filesystem::copy_file(other_path, path, std::filesystem::copy_options::overwrite_existing);
    if (entry == "model") {
      std::filesystem::copy_file(other_path + ".sum", path + ".sum",
                                 std::filesystem::copy_options::overwrite_existing);
    }
    ASSERT_FALSE(testing::ReadBytes(path) == clean_bytes);
  } else {
    Damage(path, damage);
  }

  ::testing::internal::CaptureStderr();
  const std::string scores = RunThroughCaches(setup);
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(scores, clean_scores) << "a damaged entry was used";
  EXPECT_NE(warnings.find(path + ": cache entry "), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("recomputed"), std::string::npos) << warnings;
  EXPECT_TRUE(testing::ReadBytes(path) == clean_bytes) << path << " was not rewritten whole";
  std::printf("damaged %s cache entry (%s): detected: %s", entry.c_str(), damage.c_str(),
              warnings.c_str());
}

INSTANTIATE_TEST_SUITE_P(ExperimentCaches, DamagedExperimentCache,
                         ::testing::Combine(::testing::Values("descriptors", "model"),
                                            ::testing::ValuesIn(Damages())),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param);
                         });

}  // namespace
}  // namespace cylhon::faults
