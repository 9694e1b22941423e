// scripts/reproduce.sh --dry-run: the step graph `make reproduce` runs, for each recipe of the
// shipped detectors. The default recipe trains them on train alone; --models-recipe rooms adds the
// furnished rooms it trains on, mines and measures on (train_rooms, val_rooms) before the models
// step, and every step of that graph runs with the same recipe.
#include <gtest/gtest.h>

#include <iterator>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "support/temp_dir.h"

namespace cylhon {
namespace {

std::string DryRun(const std::string& arguments, int* status) {
  std::string output;
  *status = testing::RunCommand(
      std::string(CYLHON_SOURCE_DIR) + "/scripts/reproduce.sh --dry-run " + arguments, &output);
  return output;
}

// The prerequisites of `step` in the graph ("" when the step is absent).
std::string Prerequisites(const std::string& graph, const std::string& step) {
  std::smatch match;
  const std::regex line("(^|\n)" + step + ": ([^\n]*)");
  return std::regex_search(graph, match, line) ? match[2].str() : "";
}

TEST(ReproduceGraph, TheDefaultRecipeTrainsTheModelsOnTrainAlone) {
  int status = 0;
  const std::string graph = DryRun("", &status);
  ASSERT_EQ(status, 0) << graph;
  EXPECT_EQ(Prerequisites(graph, "models"), "dataset-train");
  EXPECT_EQ(graph.find("dataset-train_rooms"), std::string::npos) << graph;
  EXPECT_EQ(graph.find("dataset-val_rooms"), std::string::npos) << graph;
}

TEST(ReproduceGraph, TheRoomsRecipeAddsItsRoomsBeforeTheModelsAndRunsEveryStepWithIt) {
  int status = 0;
  const std::string graph = DryRun("--models-recipe rooms", &status);
  ASSERT_EQ(status, 0) << graph;
  std::istringstream models(Prerequisites(graph, "models"));
  std::set<std::string> needs{std::istream_iterator<std::string>(models), {}};
  EXPECT_EQ(needs,
            (std::set<std::string>{"dataset-train", "dataset-train_rooms", "dataset-val_rooms"}));
  // Every step's command (a recipe line of the makefile) is reproduce.sh with the same recipe.
  std::istringstream lines(graph);
  int commands = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '\t') continue;
    ++commands;
    EXPECT_NE(line.find("--models-recipe rooms"), std::string::npos) << line;
  }
  EXPECT_GT(commands, 10);
}

TEST(ReproduceGraph, AnUnknownRecipeIsRefusedNamingTheOption) {
  int status = 0;
  const std::string output = DryRun("--models-recipe everything", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(output.find("--models-recipe everything"), std::string::npos) << output;
  EXPECT_EQ(output.find("models:"), std::string::npos) << output;
}

}  // namespace
}  // namespace cylhon
