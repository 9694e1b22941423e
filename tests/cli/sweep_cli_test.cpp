// `cylhon sweep` refuses a bad axis before any work: exit 1, one line naming the axis, nothing
// written. The sweep's runs: tests/integration/sweep_test.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

#include "support/cylhon_command.h"
#include "support/sweep_fixture.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;
using testing::Cylhon;
using testing::Sweep;

TEST_F(Sweep, BadAxesExitOneNamingThemAndWriteNothing) {
  const std::string out = dir_.File("out");
  for (const auto& [axis, expected] : std::vector<std::pair<std::string, std::string>>{
           {"kinect.disparity_sigma: 0.1", "unknown key 'disparity_sigma' in [kinect]"},
           {"kinnect.disparity_sigma_px: 0.1", "unknown section [kinnect] (did you mean [kinect]?)"},
           {"kinect.disparity_sigma_px: 0.1, -1", "value '-1'"},
           {"descriptor.polyhedron: cube, sphere", "value 'sphere'"},
           {"scan.grid_step_m: 0.2", "reaches no stage"},
           {"descriptor.views: cpc", "chosen by [sweep] methods"},
           {"descriptor.radius_m 0.4", "expected '[train:|test:]section.key: value, value, ...'"}}) {
    const std::string config = WriteSweep("bad.ini", "axis = " + axis + "\n", "work");
    const std::string output = Cylhon("sweep --config " + config + " --out " + out, 1);
    EXPECT_NE(output.find("axis '" + axis + "'"), std::string::npos) << output;
    EXPECT_NE(output.find(expected), std::string::npos) << output;
    EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << "one line: " << output;
  }
  // A --set axis replaces the file's: bad there too.
  const std::string config = WriteSweep("good.ini", "axis = descriptor.radius_m: 0.4\n", "work");
  const std::string output =
      Cylhon("sweep --config " + config + " --set 'sweep.axis=descriptor.radius: 1' --out " + out, 1);
  EXPECT_NE(output.find("unknown key 'radius' in [descriptor] (did you mean 'radius_m'?)"),
            std::string::npos)
      << output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir_.File("work")));
}

}  // namespace
}  // namespace cylhon
