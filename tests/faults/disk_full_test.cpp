// A disk that fills mid-write: each batch stage writes into a tmpfs half the size of its clean
// output. It must stop with one line on stderr naming the file and "no space left on device", exit
// 1, leave nothing under a final name that is not the clean run's bytes and no temporary file;
// after the file system grows, the same command completes with the clean run's bytes.
#include <gtest/gtest.h>

#include "faults/fault_support.h"

namespace cylhon::faults {
namespace {

size_t TotalBytes(const std::map<std::string, std::string>& files) {
  size_t total = 0;
  for (const auto& [name, bytes] : files) total += bytes.size();
  return total;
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

  EXPECT_EQ(full.exit_code, 1) << full.err;
  // Exactly one line that a clean run does not print (--quiet: its warnings at most), saying it
  // all.
  std::string line;
  int new_lines = 0;
  std::istringstream lines(full.err);
  for (std::string text; std::getline(lines, text);) {
    // Log lines start with the time ("[15:22:32] warning ..."): compare what follows it.
    const std::string message = text.rfind('[', 0) == 0 ? text.substr(text.find(']') + 1) : text;
    if (clean_err.find(message + "\n") != std::string::npos) continue;
    line = text + "\n";
    ++new_lines;
  }
  EXPECT_EQ(new_lines, 1) << full.err;
  EXPECT_NE(line.find("no space left on device"), std::string::npos) << line;
  EXPECT_NE(line.find(disk.path() + "/"), std::string::npos) << "names the file: " << line;
  // By its final name (simulate's files are inside its whole-run folder "<out>.tmp.<pid>/").
  if (stage != "simulate") {
    EXPECT_EQ(line.find(".tmp."), std::string::npos) << line;
  }

  // What is on the disk is whole: every file under a final name is the clean run's, no temporaries.
  const auto left = Snapshot(disk.path());
  for (const auto& [name, bytes] : left) {
    const auto clean_file = expected.find(name);
    ASSERT_NE(clean_file, expected.end()) << name << " is not an output of " << stage;
    EXPECT_TRUE(clean_file->second == bytes) << name << " is partial (" << bytes.size() << " of "
                                             << clean_file->second.size() << " bytes)";
  }
  EXPECT_TRUE(TemporaryNames(disk.path()).empty()) << Lines(TemporaryNames(disk.path()));
  EXPECT_LT(left.size(), expected.size()) << "the disk was not full enough to fail";

  // With space: the same command completes and writes the clean run's bytes.
  ASSERT_TRUE(disk.Resize(4 * clean_bytes + (1 << 20)));
  if (stage == "simulate")
    std::filesystem::remove_all(disk.path() + "/recording");  // simulate wants a new folder
  const RunResult rerun =
      RunCylhon(clean.Command(stage, disk.path()), disk.path() + "/../" + stage + "_rerun");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  const auto written = Snapshot(disk.path());
  EXPECT_EQ(written.size(), expected.size());
  for (const auto& [name, bytes] : expected) {
    const auto it = written.find(name);
    ASSERT_NE(it, written.end()) << name << " missing after the rerun";
    EXPECT_TRUE(it->second == bytes) << name << " differs from the clean run";
  }
  std::printf("disk full: %s stopped at %zu of %zu bytes with: %s", stage.c_str(), TotalBytes(left),
              clean_bytes, line.c_str());
}

INSTANTIATE_TEST_SUITE_P(BatchStages, DiskFull, ::testing::ValuesIn(BatchStages()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace cylhon::faults
