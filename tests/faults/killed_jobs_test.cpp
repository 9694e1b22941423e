// A job killed by the scheduler and rerun: each batch stage, and `cylhon experiment`, is killed
// with SIGKILL and SIGTERM in turn (faults/kill_loop.h): a stage at random times of its run, the
// experiment between its outputs (its writes are a short end of its run). Up to 20 kills per
// stage, fewer for the slow stages to keep the faults label within minutes: each kill costs half a
// clean run on average; up to 10 for the experiment. After every kill, each file under a final name
// is the clean run's bytes; after SIGTERM the job has said what was finished and left no temporary
// file. Then the same command completes and its outputs equal the clean run's bytes.
#include <gtest/gtest.h>

#include "faults/experiment_caches.h"
#include "faults/kill_loop.h"

namespace cylhon::faults {
namespace {

constexpr int kMaxKills = 20;
constexpr int kMinKills = 6;
constexpr double kSecondsPerStage = 25.0;  // kill budget per batch stage
// The experiment (a clean run of 1-2 s here, killed late in it): at most 10 kills, 10-20 s.
constexpr int kMaxExperimentKills = 10;
constexpr double kExperimentSeconds = 10.0;

int KillsFor(double clean_seconds, double budget_seconds, int most) {
  return std::clamp(static_cast<int>(budget_seconds / (0.5 * clean_seconds + 0.05)), kMinKills,
                    most);
}

void Report(const std::string& stage, double clean_seconds, const KillCounts& counts) {
  std::printf(
      "killed jobs: %s (clean run %.2f s): %d SIGKILL + %d SIGTERM survived, %d runs finished "
      "before their kill, rerun equals the clean run; last SIGTERM said: %s\n",
      stage.c_str(), clean_seconds, counts.sigkill, counts.sigterm, counts.finished_first,
      counts.sigterm_line.c_str());
}

class KilledJobs : public ::testing::TestWithParam<std::string> {};

TEST_P(KilledJobs, EveryRerunCompletesWithTheCleanBytesAndSigtermSaysWhatWasFinished) {
  const std::string stage = GetParam();
  const Baseline& clean = CleanRun();
  KillableJob job;
  job.stage = stage;
  job.dir = testing::ProgramTempDir("killed") + "/" + stage;
  job.command = clean.Command(stage, job.dir);
  job.expected = clean.Outputs(stage);
  job.whole_run_folder = stage == "simulate" ? "recording" : "";
  job.remove_outputs = [&] {
    for (const auto& [name, bytes] : job.expected) std::filesystem::remove(job.dir + "/" + name);
    std::filesystem::remove_all(job.dir + "/recording");
  };
  job.clean_seconds = clean.seconds.at(stage);
  const KillCounts counts =
      KillAndRerun(job, KillsFor(job.clean_seconds, kSecondsPerStage, kMaxKills));
  Report(stage, job.clean_seconds, counts);
  EXPECT_GT(counts.sigkill + counts.sigterm, 0) << "no kill landed inside a run";
}

INSTANTIATE_TEST_SUITE_P(BatchStages, KilledJobs, ::testing::ValuesIn(BatchStages()),
                         [](const auto& info) { return info.param; });

// The experiment fills its descriptor and model caches, then writes its results: kill i lands
// after its (i mod missing)-th new output. Its clean run is made here, in the same folder (the
// cache names follow the inputs' path).
TEST(KilledJobs, ExperimentEveryRerunCompletesWithTheCleanBytesAndSigtermSaysWhatWasFinished) {
  const ExperimentRun run{testing::ProgramTempDir("killed_experiment") + "/experiment"};
  run.PrepareInputs();
  const RunResult clean = RunCylhon(run.Command(), run.root + "/log_clean");
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  KillableJob job;
  job.stage = "experiment";
  job.dir = run.root;
  job.command = run.Command();
  job.expected = run.Outputs();
  ASSERT_EQ(job.expected.size(), 8u) << "2 descriptor stores, a model and its record, 4 results";
  job.input_prefix = ExperimentRun::InputPrefix();
  job.remove_outputs = [&] { run.RemoveOutputs(); };
  job.remove_outputs();
  job.clean_seconds = clean.seconds;
  job.kill_between_outputs = true;  // its writes are the last 0.2-0.4 s of a 1-2 s run
  const KillCounts counts =
      KillAndRerun(job, KillsFor(job.clean_seconds, kExperimentSeconds, kMaxExperimentKills));
  Report("experiment", job.clean_seconds, counts);
  EXPECT_GT(counts.sigkill + counts.sigterm, 0) << "no kill landed inside a run";
}

}  // namespace
}  // namespace cylhon::faults
