#include "body/macro.h"

#include <algorithm>
#include <array>
#include <utility>

#include "body/body.h"

namespace cylhon::body {
namespace {

using Tokens = std::vector<std::pair<std::string, double>>;

Tokens Gender(double g) { return {{"female", 1.0 - g}, {"male", g}}; }

// Adults only (age slider ≥ 0.5: 25–90 years): the baby and child targets are not vendored.
Tokens Age(double a) {
  const double old = std::clamp(2.0 * a - 1.0, 0.0, 1.0);
  return {{"young", 1.0 - old}, {"old", old}};
}

Tokens MinAverageMax(double value, const std::string& what) {
  const double max = std::max(0.0, 2.0 * value - 1.0);
  const double min = std::max(0.0, 1.0 - 2.0 * value);
  return {{"min" + what, min}, {"average" + what, 1.0 - max - min}, {"max" + what, max}};
}

}  // namespace

std::vector<WeightedTarget> MacroTargets(const BodyShape& shape) {
  const std::string dir = "targets/macrodetails/";
  std::vector<WeightedTarget> targets;
  auto add = [&](const std::string& file, double weight) {
    if (weight > 1e-6) targets.push_back({file, weight});
  };
  const std::array<std::pair<std::string, double>, 3> races = {
      {{"african", shape.african}, {"asian", shape.asian}, {"caucasian", shape.caucasian}}};
  const double race_sum = shape.african + shape.asian + shape.caucasian;
  // The ethnic targets carry the gender/age shape: {race}-{gender}-{age}, weight race·gender·age.
  for (const auto& [race, race_weight] : races)
    for (const auto& [gender, gender_weight] : Gender(shape.gender))
      for (const auto& [age, age_weight] : Age(shape.age))
        add(dir + race + "-" + gender + "-" + age + ".target",
            race_weight / race_sum * gender_weight * age_weight);
  // universal-{g}-{a}-{m}-{w} and height/{g}-{a}-{m}-{w}-{min|max}height.
  const Tokens heights = {{"minheight", std::max(0.0, 1.0 - 2.0 * shape.height)},
                          {"maxheight", std::max(0.0, 2.0 * shape.height - 1.0)}};
  for (const auto& [gender, gender_weight] : Gender(shape.gender))
    for (const auto& [age, age_weight] : Age(shape.age))
      for (const auto& [muscle, muscle_weight] : MinAverageMax(shape.muscle, "muscle"))
        for (const auto& [weight, weight_weight] : MinAverageMax(shape.weight, "weight")) {
          const std::string stem = gender + "-" + age + "-" + muscle + "-" + weight;
          const double product = gender_weight * age_weight * muscle_weight * weight_weight;
          // The average-average files are header-only: nothing to add.
          if (muscle != "averagemuscle" || weight != "averageweight")
            add(dir + "universal-" + stem + ".target", product);
          for (const auto& [height, height_weight] : heights)
            add(dir + "height/" + stem + "-" + height + ".target", product * height_weight);
        }
  return targets;
}

}  // namespace cylhon::body
