// Stale code: a shard, a stage output or a cache entry written by another code version (the git
// commit stored in every store and cache record) is never mixed into a result silently. merge
// refuses, naming both versions; a skipped output and the experiment caches warn, naming both, and
// recompute.
#include <gtest/gtest.h>

#include <fstream>

#include "core/log.h"
#include "core/version.h"
#include "faults/experiment_caches.h"
#include "faults/fault_support.h"

namespace cylhon::faults {
namespace {

constexpr const char* kOtherCommit = "0123456-older";

// A whole store (integrity record and all) like `from` but written by "another code version".
void RewriteWithOtherCommit(const std::string& from, const std::string& to) {
  DescriptorSet set = ReadDescriptors(from);
  set.attributes["git_commit"] = kOtherCommit;
  WriteDescriptors(to, set);
}

TEST(StaleCode, MergeRefusesAShardOfAnotherCodeVersionNamingBoth) {
  const Baseline& clean = CleanRun();
  const std::string dir = testing::ProgramTempDir("stale_merge");
  RewriteWithOtherCommit(clean.Path("part2.h5"), dir + "/part2.h5");
  const RunResult merge = RunCylhon("merge --quiet --out " + dir + "/merged.h5 " +
                                        clean.Path("part1.h5") + " " + dir + "/part2.h5",
                                    dir + "/merge");
  EXPECT_EQ(merge.exit_code, 1);
  EXPECT_EQ(CountLines(merge.err), 1) << merge.err;
  EXPECT_NE(merge.err.find(kOtherCommit), std::string::npos) << merge.err;
  EXPECT_NE(merge.err.find(std::string("by ") + GitCommit()), std::string::npos) << merge.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/merged.h5"));
  EXPECT_TRUE(TemporaryNames(dir).empty()) << Lines(TemporaryNames(dir));
}

TEST(StaleCode, ASkippedOutputOfAnotherCodeVersionIsRecomputedWithAWarningNamingBoth) {
  const Baseline& clean = CleanRun();
  const std::string dir = testing::ProgramTempDir("stale_output");
  RewriteWithOtherCommit(clean.Path("descriptors.h5"), dir + "/descriptors.h5");
  const RunResult rerun = RunCylhon(clean.Command("describe", dir), dir + "/describe");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.err.find(dir + "/descriptors.h5: written by cylhon commit " + kOtherCommit +
                           ", this is commit " + GitCommit() + ": recomputed"),
            std::string::npos)
      << rerun.err;
  EXPECT_TRUE(testing::ReadBytes(dir + "/descriptors.h5") ==
              clean.Outputs("describe").at("descriptors.h5"));
}

TEST(StaleCode, ExperimentCacheEntriesOfAnotherCodeVersionAreRecomputedWithAWarningNamingBoth) {
  InitLogging(false);
  const std::string work = testing::ProgramTempDir("stale_cache");
  PrepareWorkDir(work);
  const ExperimentSetup setup = CacheSetup(work);
  const std::string clean_scores = RunThroughCaches(setup);
  const std::string store = OnlyEntry(work + "/descriptors", ".h5");
  const std::string model = OnlyEntry(work + "/models", ".svm");
  ASSERT_FALSE(store.empty());
  ASSERT_FALSE(model.empty());
  const std::string store_bytes = testing::ReadBytes(store),
                    model_bytes = testing::ReadBytes(model);
  RewriteWithOtherCommit(store, store);
  std::string record = testing::ReadBytes(model + ".sum");
  const size_t commit_at = record.find("commit ");
  ASSERT_NE(commit_at, std::string::npos) << record;
  record = record.substr(0, commit_at) + "commit " + kOtherCommit + "\n";
  std::ofstream(model + ".sum", std::ios::trunc) << record;

  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunThroughCaches(setup), clean_scores);
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  for (const std::string& entry : {store, model}) {
    EXPECT_NE(warnings.find(entry + ": cache entry written by cylhon commit " + kOtherCommit +
                            ", this is commit " + GitCommit() + ": recomputed"),
              std::string::npos)
        << warnings;
  }
  EXPECT_TRUE(testing::ReadBytes(store) == store_bytes);
  EXPECT_TRUE(testing::ReadBytes(model) == model_bytes);
}

}  // namespace
}  // namespace cylhon::faults
