// A disk that fills mid-write: each batch stage writes into a tmpfs half the size of its clean
// output, and `cylhon experiment` into one that runs out in its descriptor cache, its model cache
// or its results. It must stop with one line on stderr naming the file and "no space left on
// device", exit 1, leave nothing under a final name that is not the clean run's bytes and no
// temporary file; after the file system grows, the same command completes with the clean run's
// bytes.
#include <gtest/gtest.h>
#include <sys/statvfs.h>

#include "faults/experiment_caches.h"
#include "faults/fault_support.h"

namespace cylhon::faults {
namespace {

size_t TotalBytes(const std::map<std::string, std::string>& files) {
  size_t total = 0;
  for (const auto& [name, bytes] : files) total += bytes.size();
  return total;
}

// The lines of a failed run's stderr that a clean run does not print (--quiet: its warnings at
// most). Log lines start with the time ("[15:22:32] warning ..."): what follows it is compared.
std::vector<std::string> NewLines(const std::string& err, const std::string& clean_err) {
  std::vector<std::string> found;
  std::istringstream lines(err);
  for (std::string text; std::getline(lines, text);) {
    const std::string message = text.rfind('[', 0) == 0 ? text.substr(text.find(']') + 1) : text;
    if (clean_err.find(message + "\n") == std::string::npos) found.push_back(text);
  }
  return found;
}

// Checks the stop on a full disk: exit 1, one new line naming a file under `disk` (by its final
// name unless `temporary_name_ok`) and the cause; returns that line.
std::string ExpectOneLineStop(const RunResult& full, const std::string& clean_err,
                              const std::string& disk, bool temporary_name_ok) {
  EXPECT_EQ(full.exit_code, 1) << full.err;
  const std::vector<std::string> lines = NewLines(full.err, clean_err);
  EXPECT_EQ(lines.size(), 1u) << full.err;
  const std::string line = lines.empty() ? "" : lines.front();
  EXPECT_NE(line.find("no space left on device"), std::string::npos) << line;
  EXPECT_NE(line.find(disk + "/"), std::string::npos) << "names the file: " << line;
  if (!temporary_name_ok) {
    EXPECT_EQ(line.find(".tmp."), std::string::npos) << line;
  }
  return line;
}

// Every file in `left` is one of `expected`, whole.
void ExpectOnlyWholeFiles(const std::map<std::string, std::string>& left,
                          const std::map<std::string, std::string>& expected) {
  for (const auto& [name, bytes] : left) {
    const auto clean_file = expected.find(name);
    EXPECT_NE(clean_file, expected.end()) << name << " is not an output";
    if (clean_file == expected.end()) continue;
    EXPECT_TRUE(clean_file->second == bytes) << name << " is partial (" << bytes.size() << " of "
                                             << clean_file->second.size() << " bytes)";
  }
}

class DiskFull : public ::testing::TestWithParam<std::string> {};

TEST_P(DiskFull, StopsWithOneLineLeavesNoPartialFileAndARerunWithSpaceEqualsACleanRun) {
  const std::string stage = GetParam();
  const Baseline& clean = CleanRun();
  const std::map<std::string, std::string> expected = clean.Outputs(stage);
  const size_t clean_bytes = TotalBytes(expected);
  ASSERT_GT(clean_bytes, 0u);
  const std::string clean_err = testing::ReadBytes(clean.Path("log_" + stage + ".err"));

  // Half the output fits: the stage runs out of space part way through its writes.
  Tmpfs disk(testing::ProgramTempDir("disk_full") + "/" + stage,
             std::max<size_t>(clean_bytes / 2, 8192));
  if (!disk.mounted()) GTEST_SKIP() << disk.reason();
  const RunResult full =
      RunCylhon(clean.Command(stage, disk.path()), disk.path() + "/../" + stage + "_full");
  // By its final name (simulate's files are inside its whole-run folder "<out>.tmp.<pid>/").
  const std::string line = ExpectOneLineStop(full, clean_err, disk.path(), stage == "simulate");

  // What is on the disk is whole: every file under a final name is the clean run's, no temporaries.
  const auto left = Snapshot(disk.path());
  ExpectOnlyWholeFiles(left, expected);
  EXPECT_TRUE(TemporaryNames(disk.path()).empty()) << Lines(TemporaryNames(disk.path()));
  EXPECT_LT(left.size(), expected.size()) << "the disk was not full enough to fail";

  // With space: the same command completes and writes the clean run's bytes.
  ASSERT_TRUE(disk.Resize(4 * clean_bytes + (1 << 20)));
  if (stage == "simulate")
    std::filesystem::remove_all(disk.path() + "/recording");  // simulate wants a new folder
  const RunResult rerun =
      RunCylhon(clean.Command(stage, disk.path()), disk.path() + "/../" + stage + "_rerun");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_EQ(SnapshotDifference(Snapshot(disk.path()), expected), "");
  std::printf("disk full: %s stopped at %zu of %zu bytes with: %s\n", stage.c_str(),
              TotalBytes(left), clean_bytes, line.c_str());
}

INSTANTIATE_TEST_SUITE_P(BatchStages, DiskFull, ::testing::ValuesIn(BatchStages()),
                         [](const auto& info) { return info.param; });

// Where the experiment's disk fills: inside its first descriptor store, inside its model (both
// stores fit), at the model's record (the model fits, its ".sum" does not), or in its results
// (every cache entry fits, and one page more).
struct ExperimentCut {
  std::string name;
  std::string named_folder;  // the folder of the file the error names
};

void PrintTo(const ExperimentCut& cut, std::ostream* out) { *out << cut.name; }

class DiskFullExperiment : public ::testing::TestWithParam<ExperimentCut> {};

size_t Pages(size_t bytes) { return (bytes + 4095) / 4096 * 4096; }

size_t UsedBytes(const std::string& path) {
  struct statvfs status {};
  if (statvfs(path.c_str(), &status) != 0) return 0;
  return (status.f_blocks - status.f_bfree) * status.f_frsize;
}

TEST_P(DiskFullExperiment, StopsWithOneLineLeavesNoPartialFileAndARerunWithSpaceEqualsACleanRun) {
  const ExperimentCut cut = GetParam();
  const size_t candidates_bytes = std::filesystem::file_size(CleanRun().Path("candidates.h5"));
  const size_t roomy = 2 * candidates_bytes + (16 << 20);
  Tmpfs disk(testing::ProgramTempDir("disk_full_experiment") + "/" + cut.name, roomy);
  if (!disk.mounted()) GTEST_SKIP() << disk.reason();
  // The clean run, on this disk with room (cache names and results follow the folder's path).
  const ExperimentRun run{disk.path()};
  run.PrepareInputs();
  const RunResult clean = RunCylhon(run.Command(), disk.path() + "/../" + cut.name + "_clean");
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  const std::map<std::string, std::string> expected = run.Outputs();
  run.RemoveOutputs();

  // The free space, from the clean outputs in the order they are written (tmpfs counts pages).
  size_t stores = 0, train_store = 0, model = 0, caches = 0;
  for (const auto& [name, bytes] : expected) {
    if (name.rfind("work/", 0) == 0) caches += Pages(bytes.size());
    if (name.rfind("work/descriptors/", 0) == 0) stores += Pages(bytes.size());
    if (name.rfind("work/descriptors/train-", 0) == 0) train_store = Pages(bytes.size());
    if (name.rfind("work/models/", 0) == 0 && name.size() > 4 &&
        name.compare(name.size() - 4, 4, ".svm") == 0)
      model = Pages(bytes.size());
  }
  ASSERT_GT(train_store * model, 0u) << "the clean run wrote no descriptor store or no model";
  const std::map<std::string, size_t> free_bytes = {{"descriptor_store", train_store / 2},
                                                    {"model", stores + model / 2},
                                                    {"model_record", stores + model},
                                                    {"results", caches + 4096}};
  ASSERT_TRUE(disk.Resize(UsedBytes(disk.path()) + free_bytes.at(cut.name)));
  const RunResult full = RunCylhon(run.Command(), disk.path() + "/../" + cut.name + "_full");
  const std::string line = ExpectOneLineStop(full, clean.err, disk.path(), false);
  EXPECT_NE(line.find(disk.path() + "/" + cut.named_folder), std::string::npos)
      << "the disk should have filled in " << cut.named_folder << ": " << line;
  const auto left = run.Outputs();
  ExpectOnlyWholeFiles(left, expected);
  EXPECT_TRUE(TemporaryNames(disk.path()).empty()) << Lines(TemporaryNames(disk.path()));
  EXPECT_LT(left.size(), expected.size()) << "the disk was not full enough to fail";

  // With space: the same command completes and writes the clean run's bytes.
  ASSERT_TRUE(disk.Resize(roomy));
  const RunResult rerun = RunCylhon(run.Command(), disk.path() + "/../" + cut.name + "_rerun");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_EQ(SnapshotDifference(run.Outputs(), expected), "");
  std::printf("disk full: experiment (%s) stopped with %zu of %zu outputs whole, with: %s\n",
              cut.name.c_str(), left.size(), expected.size(), line.c_str());
}

INSTANTIATE_TEST_SUITE_P(Experiment, DiskFullExperiment,
                         ::testing::Values(ExperimentCut{"descriptor_store", "work/descriptors/"},
                                           ExperimentCut{"model", "work/models/"},
                                           ExperimentCut{"model_record", "work/models/"},
                                           ExperimentCut{"results", "out/"}),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace cylhon::faults
