// Helpers of the fault tests: running the real binary (and killing it), a tmpfs that fills up,
// folder snapshots to compare bytes, and one clean tiny run of every batch stage shared by all
// fault tests.
//
// gtest_discover_tests runs every test case in its own process, so the clean run is made once per
// build of the binary into build/test_work/faults_baseline-<id>/ under a file lock, written under a
// temporary name and renamed when complete (the same protocol the fault tests check).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/rng.h"
#include "sim/assets.h"
#include "support/temp_dir.h"

namespace cylhon::faults {

namespace fs = std::filesystem;

/// \brief How a run of the binary ended.
struct RunResult {
  int exit_code = -1;  // when it exited
  int signal = 0;      // when a signal killed it
  std::string out, err;
  double seconds = 0;
};

inline std::string Quote(const std::string& text) { return "'" + text + "'"; }

/// \brief A started `cylhon ARGS` (exec'd by the shell, so `pid` is cylhon itself).
struct Started {
  pid_t pid = -1;
  std::string out_path, err_path;
  std::chrono::steady_clock::time_point start;
};

inline Started Start(const std::string& arguments, const std::string& log_stem) {
  Started started;
  started.out_path = log_stem + ".out";
  started.err_path = log_stem + ".err";
  const std::string command = "exec " + std::string(CYLHON_BINARY) + " " + arguments + " >" +
                              Quote(started.out_path) + " 2>" + Quote(started.err_path);
  started.start = std::chrono::steady_clock::now();
  started.pid = fork();
  if (started.pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return started;
}

inline RunResult Wait(const Started& started) {
  int status = 0;
  waitpid(started.pid, &status, 0);
  RunResult result;
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started.start).count();
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  result.out = testing::ReadBytes(started.out_path);
  result.err = testing::ReadBytes(started.err_path);
  return result;
}

inline RunResult RunCylhon(const std::string& arguments, const std::string& log_stem) {
  return Wait(Start(arguments, log_stem));
}

/// \brief True once `pid` is cylhon and catches SIGTERM (its handler is installed: SigCgt).
inline bool CatchesSigterm(pid_t pid) {
  std::ifstream command_line("/proc/" + std::to_string(pid) + "/cmdline");
  std::string program;
  std::getline(command_line, program, '\0');
  if (program != CYLHON_BINARY) return false;  // still the shell that execs it
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("SigCgt:", 0) != 0) continue;
    const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
    return (mask >> (SIGTERM - 1)) & 1ULL;
  }
  return false;
}

/// \brief True when `pid` has exited (a zombie counts: it is waited for later).
inline bool Exited(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  std::getline(status, text);
  const auto close = text.rfind(')');
  return text.empty() ||
         (close != std::string::npos && close + 2 < text.size() && text[close + 2] == 'Z');
}

/// \brief A tmpfs of a given size mounted on a fresh folder; `reason` says why when it cannot be.
class Tmpfs {
 public:
  Tmpfs(const std::string& path, size_t bytes) : path_(path) {
    fs::create_directories(path_);
    if (geteuid() != 0) {
      reason_ = "mounting a tmpfs needs root (euid " + std::to_string(geteuid()) + ")";
      return;
    }
    const std::string options = "size=" + std::to_string(bytes);
    if (mount("tmpfs", path_.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      reason_ = "mount -t tmpfs failed: " + std::string(std::strerror(errno));
      return;
    }
    mounted_ = true;
  }
  ~Tmpfs() {
    if (mounted_) umount2(path_.c_str(), MNT_DETACH);
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  bool mounted() const { return mounted_; }
  const std::string& reason() const { return reason_; }
  const std::string& path() const { return path_; }
  /// \brief Grows (or shrinks) the file system in place: the "rerun with space".
  bool Resize(size_t bytes) {
    const std::string options = "size=" + std::to_string(bytes);
    return mount("tmpfs", path_.c_str(), "tmpfs", MS_REMOUNT, options.c_str()) == 0;
  }

 private:
  std::string path_;
  std::string reason_;
  bool mounted_ = false;
};

/// \brief Every regular file under `dir`, relative path -> bytes.
inline std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      files[fs::relative(entry.path(), dir).string()] = testing::ReadBytes(entry.path().string());
    }
  }
  return files;
}

/// \brief Names under `dir` (recursively) that are temporary outputs ("<final>.tmp.<pid>...").
inline std::vector<std::string> TemporaryNames(const std::string& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) {
      names.push_back(entry.path().string());
    }
  }
  return names;
}

/// \brief "" when two snapshots hold the same names and bytes, else the names that differ (never
/// the bytes: they are binary).
inline std::string SnapshotDifference(const std::map<std::string, std::string>& actual,
                                      const std::map<std::string, std::string>& expected) {
  std::string text;
  for (const auto& [name, bytes] : expected) {
    const auto it = actual.find(name);
    if (it == actual.end()) {
      text += "  missing " + name + "\n";
    } else if (it->second != bytes) {
      text += "  differs " + name + " (" + std::to_string(it->second.size()) + " bytes, expected " +
              std::to_string(bytes.size()) + ")\n";
    }
  }
  for (const auto& [name, bytes] : actual) {
    if (!expected.count(name)) text += "  unexpected " + name + "\n";
  }
  return text;
}

inline std::string Lines(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += "  " + name + "\n";
  return text;
}

inline int CountLines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  if (!text.empty() && text.back() != '\n') ++lines;
  return lines;
}

/// \brief The options that make the tiny dataset in seconds: quarter-size images, no PCD copies.
inline std::string TinySimulateArguments() {
  const bool have_assets = fs::exists(fs::path(DefaultAssetCache()) / ".fetch_assets.done");
  return "--config " + std::string(CYLHON_SOURCE_DIR) + "/configs/datasets/tiny.ini" +
         " --set platform.width=320 --set platform.height=240 --set platform.focal_px=290" +
         " --set dataset.write_pcd=false --set dataset.generated_assets=" +
         (have_assets ? "false" : "true");
}

/// \brief The clean run every fault is compared with, made once per binary (see the file comment).
struct Baseline {
  std::string
      dir;  // recording/, candidates.h5, descriptors.h5, part1.h5, part2.h5, model.svm (+ layout)
  std::map<std::string, double> seconds;  // clean run time of each stage
  std::string Path(const std::string& name) const { return dir + "/" + name; }

  /// \brief The command line (without "cylhon") of each batch stage, writing into `out_dir`.
  std::string Command(const std::string& stage, const std::string& out_dir) const {
    if (stage == "simulate")
      return "simulate --quiet " + TinySimulateArguments() + " --out " + out_dir + "/recording";
    if (stage == "reconstruct")
      return "reconstruct --quiet --recording " + Path("recording") + " --out " + out_dir +
             "/candidates.h5";
    if (stage == "describe")
      return "describe --quiet --candidates " + Path("candidates.h5") + " --out " + out_dir +
             "/descriptors.h5";
    if (stage == "train")
      return "train --quiet --set svm.grid_search=false --descriptors " + Path("descriptors.h5") +
             " --out " + out_dir + "/model.svm";
    if (stage == "merge")
      return "merge --quiet --out " + out_dir + "/descriptors.h5 " + Path("part1.h5") + " " +
             Path("part2.h5");
    return "";
  }
  /// \brief The files a stage writes (relative to its out_dir) and the clean bytes of each.
  std::map<std::string, std::string> Outputs(const std::string& stage) const {
    std::map<std::string, std::string> outputs;
    if (stage == "simulate") {
      for (const auto& [name, bytes] : Snapshot(Path("recording")))
        outputs["recording/" + name] = bytes;
    } else if (stage == "reconstruct") {
      outputs["candidates.h5"] = testing::ReadBytes(Path("candidates.h5"));
    } else if (stage == "describe" || stage == "merge") {
      outputs["descriptors.h5"] = testing::ReadBytes(Path("descriptors.h5"));
    } else if (stage == "train") {
      outputs["model.svm"] = testing::ReadBytes(Path("model.svm"));
      outputs["model.svm.descriptors"] = testing::ReadBytes(Path("model.svm.descriptors"));
    }
    return outputs;
  }
};

inline const std::vector<std::string>& BatchStages() {
  static const std::vector<std::string> stages = {"simulate", "reconstruct", "describe", "train",
                                                  "merge"};
  return stages;
}

/// \brief Makes (or finds) the clean run; fails the calling test with the reason when a stage
/// fails.
inline const Baseline& CleanRun() {
  static const Baseline baseline = [] {
    Baseline made;
    struct stat binary {};
    stat(CYLHON_BINARY, &binary);
    const std::string id = std::to_string(
        StableHash(std::string(CYLHON_BINARY) + "|" + std::to_string(binary.st_size) + "|" +
                   std::to_string(binary.st_mtime) + "|" + TinySimulateArguments()) %
        1000000007ULL);
    const fs::path root = fs::current_path();  // build/test_work (ctest's working folder)
    made.dir = (root / ("faults_baseline-" + id)).string();
    const int lock = open((made.dir + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
    flock(lock, LOCK_EX);
    // Built in place (outputs name their inputs' paths, so the fault runs read these same paths);
    // seconds.txt, written last and atomically, says the run is complete.
    if (!fs::exists(made.dir + "/seconds.txt")) {
      // Clean runs of earlier builds are of no use any more.
      for (const auto& entry : fs::directory_iterator(root)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("faults_baseline-", 0) == 0 &&
            entry.path().string().rfind(made.dir, 0) != 0) {
          std::error_code ignored;
          fs::remove_all(entry.path(), ignored);
        }
      }
      fs::remove_all(made.dir);
      fs::create_directories(made.dir);
      std::ostringstream seconds;
      for (const std::string& stage : BatchStages()) {
        std::string out_dir = made.dir;
        if (stage == "merge") {  // the shards it joins; its output is compared with describe's
          for (const char* shard : {"1", "2"}) {
            const RunResult part = RunCylhon(
                "describe --quiet --candidates " + made.Path("candidates.h5") + " --shard " +
                    shard + "/2 --out " + made.Path(std::string("part") + shard + ".h5"),
                made.dir + "/log_part");
            if (part.exit_code != 0)
              throw std::runtime_error("describe --shard failed: " + part.err);
          }
          out_dir = made.dir + "/merge_out";
        }
        const RunResult result =
            RunCylhon(made.Command(stage, out_dir), made.dir + "/log_" + stage);
        if (result.exit_code != 0) throw std::runtime_error(stage + " failed: " + result.err);
        seconds << stage << " " << result.seconds << "\n";
      }
      if (testing::ReadBytes(made.dir + "/merge_out/descriptors.h5") !=
          testing::ReadBytes(made.Path("descriptors.h5"))) {
        throw std::runtime_error("merged shards differ from the single describe run");
      }
      std::ofstream(made.dir + "/seconds.tmp") << seconds.str();
      fs::rename(made.dir + "/seconds.tmp", made.dir + "/seconds.txt");
    }
    std::ifstream seconds(made.dir + "/seconds.txt");
    std::string stage;
    double value = 0;
    while (seconds >> stage >> value) made.seconds[stage] = value;
    flock(lock, LOCK_UN);
    close(lock);
    return made;
  }();
  return baseline;
}

}  // namespace cylhon::faults
