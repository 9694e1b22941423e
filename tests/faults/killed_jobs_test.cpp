// A job killed by the scheduler and rerun: each batch stage is killed with SIGKILL and SIGTERM in
// turn at random times of its run (up to 20 kills per stage, fewer for the slow stages to keep the
// faults label within minutes: each kill costs half a clean run on average). After every kill, each
// file under a final name is the clean run's bytes; after SIGTERM the job has said what was
// finished and left no temporary file. Then the same command completes and its outputs equal the
// clean run's bytes.
#include <gtest/gtest.h>

#include <random>

#include "faults/fault_support.h"

namespace cylhon::faults {
namespace {

constexpr int kMaxKills = 20;
constexpr int kMinKills = 6;
constexpr double kSecondsPerStage = 25.0;  // kill budget per stage

// Files under final names: not temporary, not inside a temporary folder.
std::map<std::string, std::string> FinalFiles(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& [name, bytes] : Snapshot(dir)) {
    if (name.find(".tmp.") == std::string::npos && name.rfind("log", 0) != 0) files[name] = bytes;
  }
  return files;
}

void ExpectWholeOrAbsent(const std::map<std::string, std::string>& expected, const std::string& dir,
                         const std::string& when) {
  for (const auto& [name, bytes] : FinalFiles(dir)) {
    const auto clean = expected.find(name);
    ASSERT_NE(clean, expected.end()) << when << ": unexpected " << name;
    EXPECT_TRUE(clean->second == bytes) << when << ": " << name << " is partial or wrong";
  }
}

bool Complete(const std::map<std::string, std::string>& expected, const std::string& dir) {
  return FinalFiles(dir) == expected;
}

class KilledJobs : public ::testing::TestWithParam<std::string> {};

TEST_P(KilledJobs, EveryRerunCompletesWithTheCleanBytesAndSigtermSaysWhatWasFinished) {
  const std::string stage = GetParam();
  const Baseline& clean = CleanRun();
  const std::map<std::string, std::string> expected = clean.Outputs(stage);
  const double clean_seconds = clean.seconds.at(stage);
  const int kills = std::clamp(static_cast<int>(kSecondsPerStage / (0.5 * clean_seconds + 0.05)),
                               kMinKills, kMaxKills);
  const std::string dir = testing::ProgramTempDir("killed") + "/" + stage;
  std::filesystem::create_directories(dir);
  std::mt19937_64 rng(StableHash(stage));
  int killed[2] = {0, 0}, finished_first = 0;
  // A run's length on this machine now: the clean run's, or the shortest run that beat its kill
  // (the clean run may have been timed under more load), so that kills land inside runs.
  double run_seconds = clean_seconds;

  for (int i = 0; i < kills; ++i) {
    const int signal = i % 2 == 0 ? SIGKILL : SIGTERM;
    const std::string log = dir + "/log" + std::to_string(i);
    const Started started = Start(clean.Command(stage, dir), log);
    if (signal ==
        SIGTERM) {  // once its handler is installed: a kill before main() is not the point
      while (!CatchesSigterm(started.pid) && !Exited(started.pid)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    // Within what is left of a clean run's time (a SIGTERM waits for the handler: start-up is
    // over).
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started.start).count();
    std::uniform_real_distribution<double> when(0.0, std::max(0.02, run_seconds - elapsed));
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    kill(started.pid, signal);
    const RunResult result = Wait(started);
    const std::string what =
        stage + " kill " + std::to_string(i) + (signal == SIGKILL ? " (SIGKILL)" : " (SIGTERM)");
    if (result.signal == signal) {
      ++killed[signal == SIGKILL ? 0 : 1];
      if (signal == SIGTERM) {
        EXPECT_NE(result.err.find("cylhon " + stage + ": terminated by SIGTERM; finished: "),
                  std::string::npos)
            << what << ": " << result.err;
        // Its own temporary files are gone (simulate's whole-run folder is the one exception: a
        // handler cannot remove a tree safely; the rerun never reads it).
        for (const std::string& name : TemporaryNames(dir)) {
          if (name.find(".tmp." + std::to_string(started.pid)) == std::string::npos) continue;
          const std::string whole_run_folder =
              dir + "/recording.tmp." + std::to_string(started.pid);
          EXPECT_TRUE(stage == "simulate" && name.rfind(whole_run_folder, 0) == 0)
              << what << " left " << name;
        }
      }
    } else {
      ASSERT_EQ(result.exit_code, 0) << what << ": " << result.err;  // it finished before the kill
      ++finished_first;
      run_seconds = std::min(run_seconds, result.seconds);
    }
    ExpectWholeOrAbsent(expected, dir, what);
    if (Complete(expected, dir)) {  // start the next kill on a fresh run
      for (const auto& [name, bytes] : expected) std::filesystem::remove(dir + "/" + name);
      std::filesystem::remove_all(dir + "/recording");
    }
  }

  // The rerun after the last kill completes with the clean bytes.
  const RunResult rerun = RunCylhon(clean.Command(stage, dir), dir + "/log_rerun");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_TRUE(Complete(expected, dir))
      << stage << ": the rerun's outputs differ from the clean run";
  std::printf(
      "killed jobs: %s (clean run %.2f s): %d SIGKILL + %d SIGTERM survived, %d runs finished "
      "before their kill, rerun equals the clean run\n",
      stage.c_str(), clean_seconds, killed[0], killed[1], finished_first);
  EXPECT_GT(killed[0] + killed[1], 0) << "no kill landed inside a run";
}

INSTANTIATE_TEST_SUITE_P(BatchStages, KilledJobs, ::testing::ValuesIn(BatchStages()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace cylhon::faults
