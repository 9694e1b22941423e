#include "classify/model_descriptors.h"

#include <sstream>
#include <vector>

#include "core/error.h"
#include "io/xz_file.h"

namespace cylhon {
namespace {

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r") - begin + 1);
}

// "key = value" -> (key, value); false for anything else.
bool SplitAssignment(const std::string& line, std::string* key, std::string* value) {
  const size_t equals = line.find('=');
  if (equals == std::string::npos) return false;
  *key = Trim(line.substr(0, equals));
  *value = Trim(line.substr(equals + 1));
  return !key->empty();
}

// [descriptor] keys that choose which rows are made (how many orientation hypotheses, the
// true-front rows, which views, which candidates are skipped), not what an index means: a model
// trained on single views scores the single view of a one-Kinect recording described with the
// default views = cpc. Layout files written before these were left out still hold them; they are
// ignored when comparing.
bool IsRowSetKey(const std::string& key) {
  return key == "descriptor.hypotheses" || key == "descriptor.true_front_rows" ||
         key == "descriptor.views" || key == "descriptor.min_points";
}

}  // namespace

std::map<std::string, std::string> DescriptorLayout(const DescriptorSet& set) {
  std::map<std::string, std::string> layout;
  layout["dimension"] = std::to_string(set.dimension);
  const auto kind = set.attributes.find("descriptor");
  layout["descriptor"] = kind == set.attributes.end() ? "cylinder" : kind->second;
  const auto options = set.attributes.find("descriptor_options");
  if (options != set.attributes.end()) {
    std::istringstream lines(options->second);
    std::string line, key, value;
    while (std::getline(lines, line)) {
      if (SplitAssignment(line, &key, &value) && !IsRowSetKey("descriptor." + key))
        layout["descriptor." + key] = value;
    }
  }
  return layout;
}

std::string ModelLayoutPath(const std::string& model_path) {
  return (IsXzPath(model_path) ? model_path.substr(0, model_path.size() - 3) : model_path) +
         ".descriptors";
}

std::string FormatModelLayout(const std::map<std::string, std::string>& layout,
                              const std::string& trained_on, const std::string& provenance) {
  std::string text =
      "# The descriptor layout this model was trained on (cylhon evaluate refuses descriptors "
      "made\n"
      "# differently). Trained on " +
      trained_on + "; " + provenance + ".\n";
  for (const auto& [key, value] : layout) text += key + " = " + value + "\n";
  return text;
}

std::map<std::string, std::string> ParseModelLayout(const std::string& text,
                                                    const std::string& path) {
  std::map<std::string, std::string> layout;
  std::istringstream lines(text);
  std::string line, key, value;
  for (int number = 1; std::getline(lines, line); ++number) {
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    if (!SplitAssignment(trimmed, &key, &value)) {
      throw Error(path + ":" + std::to_string(number) + ": expected 'key = value', got '" +
                  trimmed + "'");
    }
    layout[key] = value;
  }
  if (layout.count("dimension") == 0)
    throw Error(path + ": no 'dimension' line (not a model layout file)");
  return layout;
}

void CheckSameLayout(const std::map<std::string, std::string>& layout,
                     const std::map<std::string, std::string>& model_layout,
                     const std::string& descriptors_path, const std::string& model_layout_path) {
  auto value_in = [](const std::map<std::string, std::string>& map, const std::string& key) {
    const auto found = map.find(key);
    return found == map.end() ? std::string("(not set)") : found->second;
  };
  std::map<std::string, std::string> keys = layout;
  keys.insert(model_layout.begin(), model_layout.end());
  // The kind and the layout options before the dimension, which follows from them: "radial_cuts is
  // 4 but the model was trained on 5" says what to change.
  std::vector<std::string> order = {"descriptor"};
  for (const auto& [key, unused] : keys) {
    if (key != "descriptor" && key != "dimension" && !IsRowSetKey(key)) order.push_back(key);
  }
  order.push_back("dimension");
  for (const std::string& key : order) {
    const std::string ours = value_in(layout, key), theirs = value_in(model_layout, key);
    if (ours != theirs) {
      throw Error(descriptors_path + ": " + key + " is " + ours + " but the model was trained on " +
                  theirs + " (" + model_layout_path +
                  "): describe with the model's options or retrain");
    }
  }
}

}  // namespace cylhon
