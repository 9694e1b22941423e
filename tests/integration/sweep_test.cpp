// `cylhon sweep` through the real binary on two tiny simulated datasets (what a sweep must do):
// two axes (a simulator key and a descriptor key) give one row per point; a second run computes
// nothing; a changed descriptor axis re-describes without re-simulating; a shard killed mid-run, then
// two shards at once (racing for the shared training nodes), then a final run equal a single run's
// metrics.csv byte for byte. (A bad axis: tests/cli/sweep_cli_test.cpp.) Label `sweep`: CI's
// sanitizer pass leaves it out for time (.ci/run); the stages it runs are each tested there.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "support/cylhon_command.h"
#include "support/sweep_fixture.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;
using testing::Bytes;
using testing::Cylhon;
using testing::Sweep;

// "stage runs: simulate 3, calibrate 3, ...; cached: ..." -> {"simulate": 3, ...} (the runs only).
std::map<std::string, int> StageRuns(const std::string& output) {
  const auto start = output.find("sweep: stage runs: ");
  EXPECT_NE(start, std::string::npos) << output;
  std::map<std::string, int> runs;
  if (start == std::string::npos) return runs;
  const std::string line = output.substr(start, output.find(';', start) - start);
  const std::regex pair("([a-z]+) ([0-9]+)");
  for (std::sregex_iterator it(line.begin(), line.end(), pair), end; it != end; ++it)
    runs[(*it)[1]] = std::stoi((*it)[2]);
  return runs;
}

TEST_F(Sweep, CachesEveryNodeAndShardsEqualOneRun) {
  const std::string axes =
      "axis = kinect.disparity_sigma_px: 0.05, 0.1\naxis = descriptor.radius_m: 0.4, 0.5\n";
  const std::string config = WriteSweep("sweep.ini", axes, "work");
  const std::string out = dir_.File("out");
  // One training recording (simulator axes on the test set only), two test recordings; a model per
  // radius; every (noise, radius) point evaluated.
  const auto first = StageRuns(Cylhon("sweep --config " + config + " --out " + out));
  EXPECT_EQ(first, (std::map<std::string, int>{{"simulate", 3}, {"calibrate", 3}, {"reconstruct", 3},
                                                {"describe", 6}, {"train", 2}, {"evaluate", 4}}));
  const std::string metrics = Bytes(out + "/metrics.csv");
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 1 + 4) << metrics;  // header + points
  for (const char* value : {"\"kinect.disparity_sigma_px=0.1, descriptor.radius_m=0.5\"",
                            "\"kinect.disparity_sigma_px=0.05, descriptor.radius_m=0.4\""})
    EXPECT_NE(metrics.find(value), std::string::npos) << metrics;
  const std::string table = Bytes(out + "/table.md");
  EXPECT_NE(table.find("CPC's F on sweep_test (descriptor.radius_m = 0.4) goes from "), std::string::npos)
      << table;
  EXPECT_TRUE(fs::exists(out + "/run.ini") && fs::exists(out + "/commit.txt"));
  EXPECT_TRUE(fs::exists(out + "/plot.png") && fs::exists(out + "/cost.csv"));  // a title with a '
  EXPECT_NE(table.find("# A sweep's title, quoted\n"), std::string::npos) << table;

  // Again: every node is cached, the results the same bytes.
  const auto second = StageRuns(Cylhon("sweep --config " + config + " --out " + out));
  for (const auto& [stage, runs] : second) EXPECT_EQ(runs, 0) << stage;
  EXPECT_EQ(Bytes(out + "/metrics.csv"), metrics);

  // Only the descriptor axis changes (0.5 -> 0.6): the recordings and candidates are reused; the
  // new radius is described on the training set and both test recordings, trained once, evaluated
  // twice.
  const std::string changed = WriteSweep(
      "changed.ini", "axis = kinect.disparity_sigma_px: 0.05, 0.1\naxis = descriptor.radius_m: 0.4, 0.6\n",
      "work");
  const auto third = StageRuns(Cylhon("sweep --config " + changed + " --out " + dir_.File("changed")));
  EXPECT_EQ(third, (std::map<std::string, int>{{"simulate", 0}, {"calibrate", 0}, {"reconstruct", 0},
                                                {"describe", 3}, {"train", 1}, {"evaluate", 2}}));

  // In a fresh cache: shard 1/2 killed (SIGKILL, with the stage it runs) once its first
  // reconstruction is recorded; then both shards at once (both need the training nodes: one waits
  // on the other's lock and finds them done; 1/2 resumes at its first unfinished node); then the
  // final run computes nothing and writes the same metrics.
  const std::string sharded = WriteSweep("sharded.ini", axes, "work_sharded");
  const pid_t killed = fork();
  if (killed == 0) {
    setpgid(0, 0);
    const std::string log = dir_.File("killed.log");
    if (!freopen(log.c_str(), "w", stdout) || !freopen(log.c_str(), "a", stderr)) _exit(126);
    execl(CYLHON_BINARY, CYLHON_BINARY, "sweep", "--config", sharded.c_str(), "--out",
          dir_.File("sharded").c_str(), "--shard", "1/2", static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(killed, killed);
  const auto recorded = [&](const std::string& stage) {
    const fs::path folder = dir_.File("work_sharded") + "/" + stage;
    if (!fs::is_directory(folder)) return 0;
    int count = 0;
    for (const auto& entry : fs::directory_iterator(folder))
      count += fs::exists(entry.path() / "node.ini") ? 1 : 0;
    return count;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (recorded("reconstruct") == 0 && std::chrono::steady_clock::now() < deadline &&
         waitpid(killed, nullptr, WNOHANG) == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(-killed, SIGKILL);
  waitpid(killed, nullptr, 0);
  ASSERT_GE(recorded("reconstruct"), 1) << Bytes(dir_.File("killed.log"));
  EXPECT_EQ(recorded("evaluate"), 0) << "the shard finished before it was killed";
  std::string output;
  const std::string shard = std::string(CYLHON_BINARY) + " sweep --quiet --config " + sharded +
                            " --out " + dir_.File("sharded") + " --shard ";
  ASSERT_EQ(testing::RunCommand("(" + shard + "1/2 & " + shard + "2/2 & wait %1 && wait %2)", &output),
            0)
      << output;
  EXPECT_FALSE(fs::exists(dir_.File("sharded"))) << "a shard wrote results";
  const auto final_runs = StageRuns(Cylhon("sweep --config " + sharded + " --out " + dir_.File("sharded")));
  for (const auto& [stage, runs] : final_runs) EXPECT_EQ(runs, 0) << stage;
  EXPECT_EQ(Bytes(dir_.File("sharded") + "/metrics.csv"), metrics);
}

// [sweep] methods esf and vfh (the baselines that apply): PCL's global descriptors of
// the same candidates, trained and evaluated with the same [svm] and [eval], one row each per point.
// They read no [descriptor] key, so a descriptor axis describes and trains them once.
TEST_F(Sweep, BaselineMethodsRunPclsGlobalDescriptorsOnTheSameCandidates) {
  const std::string config =
      WriteSweep("baselines.ini", "axis = descriptor.radius_m: 0.4, 0.5\n", "work", "cpc, esf, vfh");
  const std::string out = dir_.File("out");
  const auto runs = StageRuns(Cylhon("sweep --config " + config + " --out " + out));
  // Per dataset: the cylinder at 2 radii, ESF and VFH once; trained on sweep_train, each model
  // evaluated on sweep_test.
  EXPECT_EQ(runs, (std::map<std::string, int>{{"simulate", 2}, {"calibrate", 2}, {"reconstruct", 2},
                                               {"describe", 8}, {"train", 4}, {"evaluate", 4}}));
  const std::string metrics = Bytes(out + "/metrics.csv");
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 1 + 2 * 3) << metrics;
  // A baseline's metrics at the two radii are the same numbers (the same nodes): precision .. fn,
  // the columns between the setting (one axis: no comma inside its quotes) and the point.
  for (const char* method : {"ESF", "VFH"}) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream lines(metrics);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(std::string(method) + ",", 0) != 0) continue;
      std::vector<std::string> fields;
      std::istringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
      ASSERT_GE(fields.size(), 19u) << line;
      rows.emplace_back(fields.begin() + 3, fields.begin() + 19);
    }
    ASSERT_EQ(rows.size(), 2u) << method << "\n" << metrics;
    EXPECT_EQ(rows[0], rows[1]) << method;
  }
  // The describe nodes of ESF wrote 640-dimensional rows (describe --baseline esf's summary).
  int esf_nodes = 0;
  for (const auto& entry : fs::directory_iterator(dir_.File("work") + "/describe")) {
    if (!entry.is_directory() || entry.path().filename().string().find("-esf-") == std::string::npos)
      continue;
    ++esf_nodes;
    EXPECT_NE(Bytes((entry.path() / "stage.log").string()).find("ESF rows of dimension 640"),
              std::string::npos);
  }
  EXPECT_EQ(esf_nodes, 2);
  const std::string table = Bytes(out + "/table.md");
  EXPECT_NE(table.find("ESF"), std::string::npos) << table;

  // Recorded candidates as [sweep] train and test (a user's own recordings; the paper's Fig. 9 and
  // 10 on make reproduce's stores): the reconstruct nodes' candidates.h5 copied out. Only describe,
  // train and evaluate run, in a fresh cache, and the metrics are the simulated sweep's, byte for
  // byte (the same candidates, the same dataset names).
  fs::create_directories(dir_.File("recorded"));
  for (const auto& entry : fs::directory_iterator(dir_.File("work") + "/reconstruct")) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    fs::copy_file(entry.path() / "candidates.h5",
                  dir_.File("recorded/" + name.substr(0, name.rfind('-')) + ".h5"));
  }
  const std::string train = dir_.File("recorded/sweep_train.h5"), test = dir_.File("recorded/sweep_test.h5");
  const std::string recorded = WriteSweep("recorded.ini", "axis = descriptor.radius_m: 0.4, 0.5\n",
                                          "work_recorded", "cpc, esf, vfh", train, test);
  const auto recorded_runs = StageRuns(Cylhon("sweep --config " + recorded + " --out " + dir_.File("recorded_out")));
  EXPECT_EQ(recorded_runs, (std::map<std::string, int>{{"simulate", 0}, {"calibrate", 0}, {"reconstruct", 0},
                                                        {"describe", 8}, {"train", 4}, {"evaluate", 4}}));
  EXPECT_EQ(Bytes(dir_.File("recorded_out/metrics.csv")), metrics);
  // A key of a stage that made them cannot reach them: exit 1 naming the axis and the store, no
  // output, no node.
  const std::string upstream = WriteSweep(
      "upstream.ini", "axis = kinect.disparity_sigma_px: 0.05, 0.1\naxis = descriptor.radius_m: 0.4\n",
      "work_upstream", "cpc", train, test);
  std::string output;
  EXPECT_EQ(testing::RunCommand(std::string(CYLHON_BINARY) + " sweep --config " + upstream + " --out " +
                                    dir_.File("upstream_out"), &output), 1) << output;
  EXPECT_NE(output.find("axis kinect.disparity_sigma_px changes [kinect]"), std::string::npos) << output;
  EXPECT_NE(output.find("sweep_test.h5 cannot follow"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir_.File("upstream_out")));
  EXPECT_FALSE(fs::exists(dir_.File("work_upstream")));
}

// The Slurm sweep submitter on a one-node cluster (skipped, with the reason, where Slurm cannot run):
// a 2-task array and the afterok final run give a single run's metrics.csv.
TEST_F(Sweep, SlurmArrayAndFinalJobEqualASingleRun) {
  const std::string axes = "axis = descriptor.radius_m: 0.4, 0.5\n";
  const std::string single = dir_.File("single");
  Cylhon("sweep --quiet --config " + WriteSweep("single.ini", axes, "work_single") + " --out " + single);
  std::string output;
  const int status = testing::RunCommand(
      std::string("bash ") + CYLHON_SOURCE_DIR + "/tests/integration/slurm_sweep_test.sh " +
          CYLHON_BINARY + " " + WriteSweep("slurm.ini", axes, "work_slurm") + " " +
          dir_.File("slurm") + " " + single + "/metrics.csv",
      &output);
  if (status == 77) GTEST_SKIP() << output;
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("PASS"), std::string::npos) << output;
}

}  // namespace
}  // namespace cylhon
