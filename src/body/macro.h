// Macro modifiers -> weighted morph targets (docs/MAKEHUMAN.md §3). Each slider gives per-token
// values (gender g: male = g, female = 1 − g; age a ≥ .5: old = 2a − 1, young = 1 − old; muscle and
// weight: max = max(0, 2m − 1), min = max(0, 1 − 2m), average = the rest; height: max/min
// likewise); a target's weight is the product of its file name's token values, and the mesh is v =
// v_base + Σ_t w_t·Δ_t over all vertices, helpers included.
#pragma once

#include <string>
#include <vector>

namespace cylhon::body {

struct BodyShape;

/// \brief A target file (relative to the data folder, e.g. "targets/macrodetails/...") and its
/// weight.
struct WeightedTarget {
  std::string file;
  double weight = 0;
};

/// \brief The targets a shape applies, with weights above 1e-6, in a fixed order.
std::vector<WeightedTarget> MacroTargets(const BodyShape& shape);

}  // namespace cylhon::body
