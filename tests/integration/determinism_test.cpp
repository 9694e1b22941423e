// Determinism: the same config and seed give identical bytes across runs and across
// --threads values for simulate, reconstruct and describe, through the real CLI.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "support/temp_dir.h"

namespace cylhon {
namespace {

using testing::RunCommand;
namespace fs = std::filesystem;

std::string Cylhon() { return CYLHON_BINARY; }

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Every regular file under `root`, by relative path.
std::map<std::string, std::string> FolderBytes(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), root).string()] = ReadBytes(entry.path());
  }
  return files;
}

void ExpectSameFolder(const fs::path& a, const fs::path& b) {
  const auto files_a = FolderBytes(a), files_b = FolderBytes(b);
  ASSERT_FALSE(files_a.empty()) << a;
  ASSERT_EQ(files_a.size(), files_b.size()) << a << " vs " << b;
  for (const auto& [name, bytes] : files_a) {
    const auto other = files_b.find(name);
    ASSERT_NE(other, files_b.end()) << name << " missing from " << b;
    EXPECT_TRUE(bytes == other->second) << name << " differs between " << a << " and " << b;
  }
}

void RunCli(const std::string& arguments) {
  std::string output;
  ASSERT_EQ(RunCommand(Cylhon() + " " + arguments + " --quiet", &output), 0) << arguments << "\n" << output;
}

// A small recording: 2 human + 1 object capture of one frame each, generated assets (no asset cache
// needed, so the test never skips), no calibration-target recording.
std::string SimulateArguments(const fs::path& out, int threads) {
  return "simulate --config " + std::string(CYLHON_SOURCE_DIR) +
         "/configs/datasets/tiny.ini --set dataset.generated_assets=true "
         "--set dataset.human_captures=2 --set dataset.object_captures=1 "
         "--set dataset.frames_per_session=1 --set calibration_target.enabled=false --seed 7 "
         "--threads " +
         std::to_string(threads) + " --out " + out.string();
}

TEST(Determinism, SimulateReconstructDescribeGiveIdenticalBytesAcrossRunsAndThreads) {
  testing::TempDir dir("determinism");
  const fs::path root = dir.path();
  // simulate: two runs with 1 thread, one with 2.
  ASSERT_NO_FATAL_FAILURE(RunCli(SimulateArguments(root / "sim_t1_a", 1)));
  ASSERT_NO_FATAL_FAILURE(RunCli(SimulateArguments(root / "sim_t1_b", 1)));
  ASSERT_NO_FATAL_FAILURE(RunCli(SimulateArguments(root / "sim_t2", 2)));
  ExpectSameFolder(root / "sim_t1_a", root / "sim_t1_b");
  ExpectSameFolder(root / "sim_t1_a", root / "sim_t2");

  // reconstruct and describe on the first recording, each with 1 thread twice and 2 threads.
  const fs::path recording = root / "sim_t1_a";
  std::map<std::string, std::string> candidates, descriptors;
  for (const std::string run : {"t1_a", "t1_b", "t2"}) {
    const std::string threads = run == "t2" ? "2" : "1";
    const fs::path cand = root / ("candidates_" + run + ".h5");
    const fs::path desc = root / ("descriptors_" + run + ".h5");
    ASSERT_NO_FATAL_FAILURE(RunCli("reconstruct --seed 7 --threads " + threads + " --recording " +
                                recording.string() + " --out " + cand.string()));
    // describe reads one fixed candidates file so that only its own --threads varies.
    ASSERT_NO_FATAL_FAILURE(RunCli("describe --seed 7 --threads " + threads + " --candidates " +
                                (root / "candidates_t1_a.h5").string() + " --out " + desc.string()));
    candidates[run] = ReadBytes(cand);
    descriptors[run] = ReadBytes(desc);
  }
  ASSERT_FALSE(candidates["t1_a"].empty());
  ASSERT_FALSE(descriptors["t1_a"].empty());
  EXPECT_TRUE(candidates["t1_a"] == candidates["t1_b"]) << "reconstruct: two runs differ";
  EXPECT_TRUE(candidates["t1_a"] == candidates["t2"]) << "reconstruct: --threads 1 vs 2 differ";
  EXPECT_TRUE(descriptors["t1_a"] == descriptors["t1_b"]) << "describe: two runs differ";
  EXPECT_TRUE(descriptors["t1_a"] == descriptors["t2"]) << "describe: --threads 1 vs 2 differ";
}

TEST(Determinism, ADifferentSeedChangesTheRecording) {
  // Guards the test above against a simulator that ignores the seed (identical bytes for free).
  testing::TempDir dir("determinism_seed");
  const fs::path root = dir.path();
  ASSERT_NO_FATAL_FAILURE(RunCli(SimulateArguments(root / "seed7", 1)));
  std::string arguments = SimulateArguments(root / "seed8", 1);
  arguments.replace(arguments.find("--seed 7"), 8, "--seed 8");
  ASSERT_NO_FATAL_FAILURE(RunCli(arguments));
  const auto a = FolderBytes(root / "seed7"), b = FolderBytes(root / "seed8");
  bool any_oni_differs = false;
  for (const auto& [name, bytes] : a) {
    if (name.size() > 4 && name.substr(name.size() - 4) == ".oni" && b.count(name))
      any_oni_differs |= bytes != b.at(name);
  }
  EXPECT_TRUE(any_oni_differs) << "seed 7 and seed 8 wrote identical ONI files";
}

}  // namespace
}  // namespace cylhon
