// Tiny sweeps for the tests of `cylhon sweep`: two datasets made from configs/datasets/tiny.ini and a
// sweep config over them (tests/cli/sweep_cli_test.cpp, tests/integration/sweep_test.cpp).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "sim/assets.h"
#include "support/temp_dir.h"

namespace cylhon::testing {

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// configs/datasets/tiny.ini renamed, with `humans` / `objects` captures of 2 frames.
void WriteDataset(const std::string& path, const std::string& name, int humans, int objects) {
  std::string text = Bytes(std::string(CYLHON_SOURCE_DIR) + "/configs/datasets/tiny.ini");
  text = std::regex_replace(text, std::regex("\nname = tiny"), "\nname = " + name);
  text = std::regex_replace(text, std::regex("\nhuman_captures = [0-9]+"),
                            "\nhuman_captures = " + std::to_string(humans));
  text = std::regex_replace(text, std::regex("\nobject_captures = [0-9]+"),
                            "\nobject_captures = " + std::to_string(objects));
  text = std::regex_replace(text, std::regex("\nwrite_pcd = true"), "\nwrite_pcd = false");
  std::ofstream(path) << text;
}

class Sweep : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteDataset(dir_.File("sweep_train.ini"), "sweep_train", 2, 2);
    WriteDataset(dir_.File("sweep_test.ini"), "sweep_test", 2, 2);
    assets_ = std::filesystem::exists(DefaultAssetCache()) ? "false" : "true";
  }
  // A sweep config: `axes` lines under [sweep], nodes in `work`; the datasets simulated from the two
  // configs, or `train` and `test` as given (recorded candidates).
  std::string WriteSweep(const std::string& name, const std::string& axes, const std::string& work,
                         const std::string& methods = "cpc", const std::string& train = "",
                         const std::string& test = "") {
    const std::string path = dir_.File(name);
    std::ofstream(path) << "[sweep]\n" << axes << "train = "
                        << (train.empty() ? dir_.File("sweep_train.ini") : train)
                        << "\ntest = " << (test.empty() ? dir_.File("sweep_test.ini") : test)
                        << "\nsimulator_axes_on = test\nmethods = " << methods << "\ntitle = A sweep's title, quoted\nwork_dir = "
                        << dir_.File(work) << "\n[dataset]\ngenerated_assets = " << assets_
                        << "\n[svm]\ngrid_search = false\n[eval]\nbootstrap_replicates = 20\n";
    return path;
  }
  TempDir dir_{"sweep"};
  std::string assets_;
};

}  // namespace cylhon::testing
