// The command line as scripts and reviewers call it (DESIGN §7): help, version, config validation
// before any work, exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/temp_dir.h"

namespace cylhon {
namespace {

using testing::RunCommand;

std::string Cylhon() { return CYLHON_BINARY; }

TEST(Cli, HelpListsAllElevenSubcommands) {
  std::string output;
  ASSERT_EQ(RunCommand(Cylhon() + " --help", &output), 0) << output;
  for (const char* name : {"simulate", "calibrate", "import", "reconstruct", "describe", "train",
                           "evaluate", "experiment", "detect", "merge", "info"}) {
    EXPECT_NE(output.find(std::string("  ") + name + " "), std::string::npos) << name << "\n" << output;
  }
  ASSERT_EQ(RunCommand(Cylhon() + " info --help", &output), 0) << output;
  EXPECT_NE(output.find("usage: cylhon info"), std::string::npos) << output;
}

TEST(Cli, VersionNamesTheCommit) {
  std::string output;
  ASSERT_EQ(RunCommand(Cylhon() + " --version", &output), 0);
  EXPECT_NE(output.find("commit "), std::string::npos) << output;
  EXPECT_EQ(output.find("commit unknown"), std::string::npos) << output;
}

TEST(Cli, BadUsageExitsTwo) {
  std::string output;
  EXPECT_EQ(RunCommand(Cylhon() + " frobnicate", &output), 2) << output;
  EXPECT_EQ(RunCommand(Cylhon() + " info --no-such-flag", &output), 2) << output;
  EXPECT_EQ(RunCommand(Cylhon() + " info", &output), 2) << output;
}

TEST(Cli, TypoInConfigIsRefusedBeforeAnyWork) {
  testing::TempDir dir("cli_typo");
  const std::string config = dir.File("bad.ini");
  std::ofstream(config) << "[descriptor]\nradiuss = 0.5\n";
  const std::string out = dir.File("out.h5");
  std::string output;
  EXPECT_EQ(RunCommand(Cylhon() + " info --config " + config + " " + config, &output), 1) << output;
  EXPECT_NE(output.find("radiuss"), std::string::npos) << output;
  EXPECT_NE(output.find("bad.ini:2"), std::string::npos) << output;
  EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << "one line: " << output;
  // The same through a stage command: nothing is written.
  RunCommand(Cylhon() + " describe --config " + config + " --candidates none.h5 --out " + out, &output);
  EXPECT_NE(output.find("radiuss"), std::string::npos) << output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, WrongTypeAndRangeViaSetAreRefused) {
  std::string output;
  EXPECT_EQ(RunCommand(Cylhon() + " info --set run.threads=zero /nonexistent", &output), 1) << output;
  EXPECT_NE(output.find("run] threads"), std::string::npos) << output;
  EXPECT_EQ(RunCommand(Cylhon() + " info --seed -4 /nonexistent", &output), 1) << output;
  EXPECT_NE(output.find("out of range"), std::string::npos) << output;
  EXPECT_EQ(RunCommand(Cylhon() + " info --set nosection.key=1 /nonexistent", &output), 1) << output;
  EXPECT_NE(output.find("unknown section [nosection]"), std::string::npos) << output;
}

TEST(Cli, DefaultConfigIsInStepWithTheCode) {
  std::string output;
  ASSERT_EQ(RunCommand(Cylhon() + " --print-default-config", &output), 0);
  std::ifstream file(std::string(CYLHON_SOURCE_DIR) + "/configs/default.ini");
  std::stringstream committed;
  committed << file.rdbuf();
  EXPECT_EQ(committed.str(), output)
      << "configs/default.ini is stale: run `build/cylhon --print-default-config > configs/default.ini`";
  // And it validates.
  EXPECT_EQ(RunCommand(Cylhon() + " info --config " + CYLHON_SOURCE_DIR + "/configs/default.ini /nonexistent",
                       &output),
            1);
  EXPECT_NE(output.find("no such file"), std::string::npos) << output;
}

TEST(Cli, InfoRefusesNonStores) {
  testing::TempDir dir("cli_info");
  std::ofstream(dir.File("x.h5")) << "garbage";
  std::string output;
  EXPECT_EQ(RunCommand(Cylhon() + " info " + dir.File("x.h5"), &output), 1) << output;
  EXPECT_NE(output.find("x.h5"), std::string::npos) << output;
}

}  // namespace
}  // namespace cylhon
