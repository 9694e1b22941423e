#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/log.h"
#include "core/run_options.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cylhon_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(AtomicOutput, NothingIsLeftWhenTheWriterFails) {
  const fs::path dir = TempDir("atomic_fail");
  const std::string final_path = (dir / "out" / "result.h5").string();
  try {
    AtomicOutput output(final_path);
    std::ofstream(output.temp_path()) << "partial";
    throw Error("simulated failure half way");
  } catch (const Error&) {
  }
  EXPECT_FALSE(fs::exists(final_path));
  int leftover = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) leftover += entry.is_regular_file();
  EXPECT_EQ(leftover, 0);
  fs::remove_all(dir);
}

TEST(AtomicOutput, CommitMovesIntoPlaceAndReplaces) {
  const fs::path dir = TempDir("atomic_ok");
  const std::string path = (dir / "a.txt").string();
  WriteTextFileAtomically(path, "first");
  WriteTextFileAtomically(path, "second");
  EXPECT_EQ(ReadTextFile(path), "second");
  EXPECT_THROW(ReadTextFile((dir / "missing.txt").string()), Error);
  fs::remove_all(dir);
}

TEST(Shard, ParsesAndPartitions) {
  const Shard shard = Shard::Parse("2/3");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 3);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/", "/2", "1/2x"}) {
    EXPECT_THROW(Shard::Parse(bad), UsageError) << bad;
  }
  // Every item belongs to exactly one shard.
  for (size_t item = 0; item < 50; ++item) {
    int owners = 0;
    for (int k = 1; k <= 4; ++k) owners += Shard{k, 4}.Owns(item);
    EXPECT_EQ(owners, 1);
  }
}

TEST(Progress, LineShowsCountRateAndEta) {
  Progress progress("describe", 10);
  progress.Tick(5);
  const std::string line = progress.Line();
  EXPECT_NE(line.find("describe: 5/10 (50%)"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA"), std::string::npos) << line;
}

}  // namespace
}  // namespace cylhon
