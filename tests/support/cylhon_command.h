// Running the cylhon binary from a test: the exit status checked, the output returned.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "support/temp_dir.h"

namespace cylhon::testing {

/// \brief Runs `cylhon arguments` (with `environment`, "NAME=value ...", in front when given),
/// expects exit status `expected` and returns stdout + stderr.
inline std::string Cylhon(const std::string& arguments, int expected = 0,
                          const std::string& environment = "") {
  const std::string prefix = environment.empty() ? "" : environment + " ";
  std::string output;
  const int status = RunCommand(prefix + std::string(CYLHON_BINARY) + " " + arguments, &output);
  EXPECT_EQ(status, expected) << prefix << arguments << "\n" << output;
  return output;
}

}  // namespace cylhon::testing
