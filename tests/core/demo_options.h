// The demo [demo] section shared by the config tests (good input in config_test.cpp, bad input in
// config_bad_input_test.cpp).
#pragma once

#include <string>
#include <vector>

#include "core/config.h"

namespace cylhon::testing {

enum class Shape { kCube, kOctahedron };

struct DemoOptions {
  double radius_m = 0.5;
  int azimuth_cuts = 8;
  bool equal_area = false;
  std::string name = "x";
  Shape shape = Shape::kOctahedron;
  std::vector<std::string> axes;
};

inline const OptionsBinding<DemoOptions>& Binding() {
  static const auto* binding = [] {
    auto* b = new OptionsBinding<DemoOptions>("demo", "a demo section");
    b->Real("radius_m", &DemoOptions::radius_m, 0.05, 5.0, "cylinder radius")
        .Int("azimuth_cuts", &DemoOptions::azimuth_cuts, 1, 64, "sectors")
        .Flag("equal_area", &DemoOptions::equal_area, "equal-area rings")
        .Text("name", &DemoOptions::name, "a name")
        .Choice("shape", &DemoOptions::shape,
                {{"cube", Shape::kCube}, {"octahedron", Shape::kOctahedron}}, "polyhedron")
        .Lines("axes", &DemoOptions::axes, "a repeatable key");
    return b;
  }();
  return *binding;
}

inline Schema DemoSchema() {
  Schema schema;
  schema.Add(Binding().spec());
  return schema;
}

/// \brief The error Validate() gives for `text` as demo.ini, or "" when it passes.
inline std::string ValidationError(const std::string& text) {
  try {
    Config::FromText(text, "demo.ini").Validate(DemoSchema());
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

}  // namespace cylhon::testing
