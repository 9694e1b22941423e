// The loop of the killed-job tests: one cylhon command killed with SIGKILL and SIGTERM in turn at
// random times of its run. After every kill, each file under a final name is the clean run's
// bytes; after SIGTERM the job has said what was finished and left none of its temporary files.
// Then the same command completes and its outputs equal the clean run's bytes.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

#include "faults/fault_support.h"

namespace cylhon::faults {

/// \brief A command to kill and what a clean run of it wrote.
struct KillableJob {
  std::string stage;    // the subcommand: its SIGTERM line starts "cylhon <stage>: "
  std::string command;  // the arguments of cylhon; it writes under `dir`
  std::string dir;      // its outputs; the kills' logs go here too (log*)
  std::map<std::string, std::string> expected;  // outputs relative to `dir` -> the clean bytes
  std::string
      input_prefix;  // names under `dir` starting with it are inputs, not outputs ("": none)
  // A temporary folder SIGTERM may leave: "<dir>/<name>.tmp.<pid>/" (simulate's whole-run folder;
  // a handler cannot remove a tree safely, and the rerun never reads it). "": none.
  std::string whole_run_folder;
  std::function<void()> remove_outputs;  // for a fresh run once one has completed
  double clean_seconds = 0;              // the clean run's time
  // Kill i at a random time of the run (false), or once the run has put k more outputs under
  // final names, k = i mod (outputs still missing), then 0-10 ms later (k = 0: a random time).
  // For a job whose writes are a short part of its run, so that kills land between them.
  bool kill_between_outputs = false;
};

/// \brief How the kills of a KillAndRerun went.
struct KillCounts {
  int sigkill = 0, sigterm = 0;  // runs that died of the signal
  int finished_first = 0;        // runs that completed before their kill
  std::string sigterm_line;      // what the last terminated run said
};

/// \brief Files under final names: not temporary, not inside a temporary folder, not logs, not
/// inputs.
inline std::map<std::string, std::string> FinalFiles(const std::string& dir,
                                                     const std::string& input_prefix) {
  std::map<std::string, std::string> files;
  for (const auto& [name, bytes] : Snapshot(dir)) {
    if (name.find(".tmp.") != std::string::npos || name.rfind("log", 0) == 0) continue;
    if (!input_prefix.empty() && name.rfind(input_prefix, 0) == 0) continue;
    files[name] = bytes;
  }
  return files;
}

/// \brief How many outputs are under final names in `dir` (FinalFiles' names, without reading).
inline size_t CountFinalFiles(const std::string& dir, const std::string& input_prefix) {
  size_t count = 0;
  // A file or folder may be renamed or removed while it is listed (the job runs): nothing here
  // asks the file system about an entry again (std::filesystem::relative would, and throws when
  // the entry has gone).
  std::error_code error;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
    const std::string name = it->path().lexically_relative(dir).string();
    std::error_code gone;
    if (!it->is_regular_file(gone) || name.find(".tmp.") != std::string::npos ||
        name.rfind("log", 0) == 0 || (!input_prefix.empty() && name.rfind(input_prefix, 0) == 0))
      continue;
    ++count;
  }
  return count;
}

/// \brief Kills `job` `kills` times (SIGKILL, SIGTERM, SIGKILL, ...), checking each kill as the
/// file comment says, then reruns it and checks the rerun's outputs. Seeded by the stage's name.
inline KillCounts KillAndRerun(const KillableJob& job, int kills) {
  KillCounts counts;
  std::filesystem::create_directories(job.dir);
  std::mt19937_64 rng(StableHash(job.stage));
  // A run's length on this machine now: the clean run's, or the shortest run that beat its kill
  // (the clean run may have been timed under more load), so that kills land inside runs.
  double run_seconds = job.clean_seconds;
  const auto check_whole_or_absent = [&](const std::string& when) {
    for (const auto& [name, bytes] : FinalFiles(job.dir, job.input_prefix)) {
      const auto clean = job.expected.find(name);
      EXPECT_NE(clean, job.expected.end()) << when << ": unexpected " << name;
      if (clean != job.expected.end()) {
        EXPECT_TRUE(clean->second == bytes) << when << ": " << name << " is partial or wrong";
      }
    }
  };

  for (int i = 0; i < kills; ++i) {
    const int signal = i % 2 == 0 ? SIGKILL : SIGTERM;
    const size_t present = CountFinalFiles(job.dir, job.input_prefix);
    const size_t more_outputs = job.kill_between_outputs && present < job.expected.size()
                                    ? static_cast<size_t>(i) % (job.expected.size() - present)
                                    : 0;
    const Started started = Start(job.command, job.dir + "/log" + std::to_string(i));
    if (signal ==
        SIGTERM) {  // once its handler is installed: a kill before main() is not the point
      while (!CatchesSigterm(started.pid) && !Exited(started.pid)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    if (more_outputs > 0) {
      while (CountFinalFiles(job.dir, job.input_prefix) < present + more_outputs &&
             !Exited(started.pid)) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      std::uniform_real_distribution<double> when(0.0, 0.01);
      std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    } else {
      // Within what is left of a run's time (a SIGTERM waits for the handler: start-up is over).
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started.start).count();
      std::uniform_real_distribution<double> when(0.0, std::max(0.02, run_seconds - elapsed));
      std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    }
    kill(started.pid, signal);
    const RunResult result = Wait(started);
    const std::string what = job.stage + " kill " + std::to_string(i) +
                             (signal == SIGKILL ? " (SIGKILL)" : " (SIGTERM)");
    if (result.signal == signal) {
      ++(signal == SIGKILL ? counts.sigkill : counts.sigterm);
      if (signal == SIGTERM) {
        const size_t line =
            result.err.find("cylhon " + job.stage + ": terminated by SIGTERM; finished: ");
        EXPECT_NE(line, std::string::npos) << what << ": " << result.err;
        if (line != std::string::npos)
          counts.sigterm_line = result.err.substr(line, result.err.find('\n', line) - line);
        for (const std::string& name : TemporaryNames(job.dir)) {
          if (name.find(".tmp." + std::to_string(started.pid)) == std::string::npos) continue;
          const std::string whole_run_folder =
              job.dir + "/" + job.whole_run_folder + ".tmp." + std::to_string(started.pid);
          EXPECT_TRUE(!job.whole_run_folder.empty() && name.rfind(whole_run_folder, 0) == 0)
              << what << " left " << name;
        }
      }
    } else {
      EXPECT_EQ(result.exit_code, 0) << what << ": " << result.err;  // it finished before the kill
      if (result.exit_code != 0) return counts;
      ++counts.finished_first;
      run_seconds = std::min(run_seconds, result.seconds);
    }
    check_whole_or_absent(what);
    if (FinalFiles(job.dir, job.input_prefix) == job.expected) job.remove_outputs();
  }

  // The rerun after the last kill completes with the clean bytes.
  const RunResult rerun = RunCylhon(job.command, job.dir + "/log_rerun");
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_EQ(SnapshotDifference(FinalFiles(job.dir, job.input_prefix), job.expected), "")
      << job.stage << ": the rerun's outputs differ from the clean run";
  return counts;
}

}  // namespace cylhon::faults
