// Racing writers: N = 2, 4, 8 jobs fill the same cache entries at the same moment, as array tasks
// on a shared file system do: N `cylhon describe` runs with one --out, and N processes filling the
// experiment caches (descriptor store, libsvm model) of one work folder. All succeed, every entry
// is whole and byte-identical to a clean run's, no job warns of a damaged entry (it would have seen
// a half-written file under a final name), and no temporary file is left.
#include <gtest/gtest.h>

#include "core/log.h"
#include "faults/experiment_caches.h"
#include "faults/fault_support.h"

namespace cylhon::faults {
namespace {

class RacingWriters : public ::testing::TestWithParam<int> {};

TEST_P(RacingWriters, DescribeRunsWithOneOutputAllSucceedWithTheCleanBytes) {
  const int writers = GetParam();
  const Baseline& clean = CleanRun();
  const std::string dir =
      testing::ProgramTempDir("racing_describe") + "/" + std::to_string(writers);
  std::filesystem::create_directories(dir);
  std::vector<Started> jobs;
  for (int i = 0; i < writers; ++i)
    jobs.push_back(Start(clean.Command("describe", dir), dir + "/log" + std::to_string(i)));
  for (int i = 0; i < writers; ++i) {
    const RunResult result = Wait(jobs[i]);
    EXPECT_EQ(result.exit_code, 0) << "writer " << i << ": " << result.err;
    EXPECT_EQ(result.err.find("damaged"), std::string::npos)
        << "writer " << i << ": " << result.err;
  }
  EXPECT_TRUE(testing::ReadBytes(dir + "/descriptors.h5") ==
              clean.Outputs("describe").at("descriptors.h5"));
  EXPECT_TRUE(TemporaryNames(dir).empty()) << Lines(TemporaryNames(dir));
  std::printf(
      "racing writers: %d describe jobs, one output: all succeeded, bytes equal the clean run\n",
      writers);
}

TEST_P(RacingWriters, ExperimentCacheFillersAllSucceedWithIdenticalWholeEntries) {
  const int writers = GetParam();
  InitLogging(true);  // warnings only: a damaged-entry warning is what must not appear
  const std::string root = testing::ProgramTempDir("racing_caches") + "/" + std::to_string(writers);
  // The reference: one filler alone, in the same folder (entries name the candidates' path), whose
  // entries are then removed for the racers to fill again.
  const std::string work = root + "/shared";
  PrepareWorkDir(work);
  const std::string expected_scores = RunThroughCaches(CacheSetup(work));
  const auto expected_entries = Snapshot(work + "/models");
  const auto expected_descriptors = Snapshot(work + "/descriptors");
  ASSERT_FALSE(expected_entries.empty());
  ASSERT_FALSE(expected_descriptors.empty());
  std::filesystem::remove_all(work + "/models");
  std::filesystem::remove_all(work + "/descriptors");
  int go[2];
  ASSERT_EQ(pipe(go), 0);
  std::vector<pid_t> children;
  for (int i = 0; i < writers; ++i) {
    const pid_t child = fork();
    if (child == 0) {
      // Start together: block until the parent closes the pipe.
      close(go[1]);
      char byte;
      while (read(go[0], &byte, 1) > 0) {
      }
      const std::string log = work + "/../filler" + std::to_string(i);
      if (std::freopen((log + ".err").c_str(), "w", stderr) == nullptr)
        _exit(5);  // the logger's too
      int status = 3;
      try {
        status = RunThroughCaches(CacheSetup(work)) == expected_scores ? 0 : 4;
      } catch (const std::exception& error) {
        std::fprintf(stderr, "error: %s\n", error.what());
      }
      std::fflush(stderr);
      _exit(status);
    }
    children.push_back(child);
  }
  close(go[0]);
  close(go[1]);
  for (int i = 0; i < writers; ++i) {
    int status = 0;
    waitpid(children[i], &status, 0);
    const std::string err = testing::ReadBytes(work + "/../filler" + std::to_string(i) + ".err");
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "filler " << i << " (4: other scores than a lone run's): " << err;
    EXPECT_EQ(err.find("damaged"), std::string::npos)
        << "filler " << i << " saw a half-written entry: " << err;
  }
  EXPECT_EQ(SnapshotDifference(Snapshot(work + "/models"), expected_entries), "");
  EXPECT_EQ(SnapshotDifference(Snapshot(work + "/descriptors"), expected_descriptors), "");
  EXPECT_TRUE(TemporaryNames(work).empty()) << Lines(TemporaryNames(work));
  std::printf(
      "racing writers: %d experiment-cache fillers, one work folder: all succeeded, %zu entries "
      "identical to a lone run's\n",
      writers, expected_entries.size() + expected_descriptors.size());
}

INSTANTIATE_TEST_SUITE_P(Writers, RacingWriters, ::testing::Values(2, 4, 8),
                         [](const auto& info) { return "N" + std::to_string(info.param); });

}  // namespace
}  // namespace cylhon::faults
