// scripts/reproduce.sh --dry-run: the step graph `make reproduce` runs, for each recipe of the
// shipped detectors. The default recipe trains them on train alone; --models-recipe rooms adds the
// furnished rooms it trains on, mines and measures on (train_rooms, val_rooms) before the models
// step, and every step of that graph runs with the same recipe.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "sim/assets.h"
#include "support/cylhon_command.h"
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

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

TEST(ReproduceModels, EachRecipeWritesTheFourModelsAndItsProvenance) {
  namespace fs = std::filesystem;
  testing::TempDir dir("reproduce_models");
  const std::string work = dir.File("work");
  fs::create_directories(work + "/recordings");
  fs::create_directories(work + "/candidates");
  const std::string assets = std::string(" --set dataset.generated_assets=") +
                             (fs::exists(DefaultAssetCache()) ? "false" : "true");
  testing::Cylhon("simulate --quiet --config " + std::string(CYLHON_SOURCE_DIR) +
                  "/configs/datasets/tiny.ini" + assets + " --out " + work + "/recordings/train");
  testing::Cylhon("reconstruct --quiet --recording " + work + "/recordings/train --out " + work +
                  "/candidates/train.h5");
  for (const char* rooms : {"train_rooms", "val_rooms"})
    fs::create_directory_symlink(work + "/recordings/train", work + "/recordings/" + rooms);
  fs::create_symlink(work + "/candidates/train.h5", work + "/candidates/train_rooms.h5");
  const std::string build = fs::path(CYLHON_BINARY).parent_path().string();
  for (const std::string recipe : {"train", "rooms"}) {
    const std::string models = dir.File("models_" + recipe);
    fs::create_directories(models);
    std::string output;
    ASSERT_EQ(
        testing::RunCommand(std::string(CYLHON_SOURCE_DIR) + "/scripts/reproduce.sh --jobs 2" +
                                " --build " + build + " --work " + work +
                                " --models-only --models-recipe " + recipe + " --models " + models,
                            &output),
        0)
        << output;
    for (const char* file : {"cpc.svm.xz", "spc.svm.xz", "first_pass/cpc.svm.xz",
                             "first_pass/spc.svm.xz", "cpc.svm.descriptors", "PROVENANCE"})
      EXPECT_TRUE(fs::exists(models + "/" + file)) << recipe << ": " << file;
    const std::string provenance = ReadText(models + "/PROVENANCE");
    // Each model's section holds train's report.
    EXPECT_NE(provenance.find("first_pass/spc.svm.xz = svm.kernel = linear"), std::string::npos)
        << provenance;
    EXPECT_NE(provenance.find("  training rows: "), std::string::npos) << provenance;
    const bool rooms = recipe == "rooms";
    EXPECT_EQ(provenance.find("round 1, descriptor.views = single:") != std::string::npos, rooms)
        << provenance;
    EXPECT_EQ(provenance.find("  mined in train_rooms: ") != std::string::npos, rooms)
        << provenance;
    EXPECT_EQ(provenance.find("  val_rooms: ") != std::string::npos, rooms) << provenance;
    EXPECT_EQ(provenance.find("Platt's sigmoid on 2 subject-grouped folds") != std::string::npos,
              rooms)
        << provenance;
  }
}

}  // namespace
}  // namespace cylhon
