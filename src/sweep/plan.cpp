// [sweep] parsed into a plan: the axes (each value checked by its key), the points, the datasets.
#include <algorithm>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "core/rng.h"
#include "core/text.h"
#include "io/stores.h"
#include "sweep/stage_graph.h"

namespace cylhon {

const OptionsBinding<SweepOptions>& SweepOptionsBinding() {
  using O = SweepOptions;
  static const OptionsBinding<SweepOptions> binding = [] {
    OptionsBinding<SweepOptions> b("sweep",
                                   "cylhon sweep: ablations over any key of any stage");
    b.Lines("axis", &O::axis,
            "an axis, [train:|test:]section.key: v1, v2, ... (every dataset, or the training / the test "
            "datasets only; a value holding a comma cannot be swept)")
        .Choice("combine", &O::combine, {{"grid", SweepCombine::kGrid}, {"zip", SweepCombine::kZip}},
                "several axes: every combination (grid) or their i-th values together (zip)")
        .Text("zipped", &O::zipped,
              "comma list of axes that take their i-th values together (the same number of "
              "values each); they form a grid with the other axes")
        .Text("train", &O::train,
              "the training dataset: its config (simulated), or recorded candidates, a "
              "candidates.h5 (described, trained and evaluated as they are); its file name is its "
              "name")
        .Text("test", &O::test, "comma list of the test datasets: configs or candidates.h5 files")
        .Lines("train_set", &O::train_set, "section.key=value for the training dataset only")
        .Lines("test_set", &O::test_set, "section.key=value for every test dataset")
        .Choice("simulator_axes_on", &O::simulator_axes_on,
                {{"all", SimulatorAxesOn::kAll}, {"test", SimulatorAxesOn::kTest}},
                "which datasets a simulator axis changes: all, or the test sets only (one training "
                "set for every point)")
        .Text("methods", &O::methods,
              "comma list of cpc (model on complete point clouds), spc (on single Kinect views), "
              "max-spc (the best of a cluster's views under the spc model), esf and vfh (PCL's "
              "global descriptors of the complete point clouds, Table 2's baselines, with the same "
              "[svm] and [eval])")
        .Text("work_dir", &O::work_dir,
              "the node cache: <work_dir>/<stage>/<dataset>-<hash> (shared by every sweep)")
        .Text("title", &O::title, "heading of table.md and plot.png (empty: the config's name)")
        .Flag("plot", &O::plot, "draw plot.png with scripts/plot_sweep.py (matplotlib)")
        .Check([](const O& o) -> std::string {
          if (o.train.empty()) return "train: a training dataset config is needed";
          if (o.test.empty()) return "test: at least one test dataset config is needed";
          if (o.work_dir.empty()) return "work_dir: must not be empty";
          return "";
        });
    return b;
  }();
  return binding;
}

namespace sweep_detail {

const std::vector<GraphStage>& GraphStages() {
  static const std::vector<GraphStage> stages = {
      {"simulate", {"run", "dataset", "scene", "platform", "kinect", "calibration_target"}},
      {"calibrate", {"calibrate"}},
      {"reconstruct", {"reconstruct"}},
      {"describe", {"descriptor", "scan_negatives"}},
      {"train", {"svm"}},
      {"evaluate", {"eval"}},
  };
  return stages;
}

int StageOfSection(const std::string& section) {
  const auto& stages = GraphStages();
  for (size_t i = 0; i < stages.size(); ++i) {
    const auto& sections = stages[i].sections;
    if (std::find(sections.begin(), sections.end(), section) != sections.end())
      return static_cast<int>(i);
  }
  return -1;
}

bool MakesCandidates(const std::string& section) {
  const int owner = StageOfSection(section);
  return owner >= 0 && owner < StageOfSection("descriptor") && section != "run";
}

namespace {

// The [sweep] methods: name, what it describes (ViewsOfMethod), label in the results.
struct MethodInfo {
  const char* name;
  const char* views;
  const char* label;
};
constexpr MethodInfo kMethods[] = {{"cpc", "cpc", "CPC"},
                                   {"spc", "single", "SPC"},
                                   {"max-spc", "single", "Max-SPC"},
                                   {"esf", "esf", "ESF"},
                                   {"vfh", "vfh", "VFH"}};

const MethodInfo* FindMethod(const std::string& method) {
  for (const MethodInfo& info : kMethods)
    if (method == info.name) return &info;
  return nullptr;
}

// "cpc, spc, max-spc, esf, vfh".
std::string MethodNames() {
  std::string names;
  for (const MethodInfo& info : kMethods) names += (names.empty() ? "" : ", ") + std::string(info.name);
  return names;
}

}  // namespace

std::string ViewsOfMethod(const std::string& method) {
  const MethodInfo* info = FindMethod(method);
  CYLHON_CHECK(info != nullptr);
  return info->views;
}

std::string MethodLabel(const std::string& method) {
  const MethodInfo* info = FindMethod(method);
  CYLHON_CHECK(info != nullptr);
  return info->label;
}

}  // namespace sweep_detail

namespace {

using sweep_detail::StageOfSection;
namespace fs = std::filesystem;

bool IsSimulatorSection(const std::string& section) {
  return StageOfSection(section) == 0 && section != "run";
}

// "section.key: v1, v2" -> an axis whose every value its key accepts.
SweepAxis ParseAxis(const std::string& text, const std::string& where, const Schema& schema) {
  const std::string prefix = where + ": [sweep] axis '" + text + "': ";
  std::string role, rest = TrimBlanks(text);
  for (const char* prefix_role : {"train", "test"}) {
    const std::string tag = std::string(prefix_role) + ":";
    if (rest.rfind(tag, 0) == 0) {
      role = prefix_role;
      rest = TrimBlanks(rest.substr(tag.size()));
    }
  }
  const auto colon = rest.find(':');
  const std::string name = TrimBlanks(rest.substr(0, colon));
  const auto dot = name.find('.');
  if (colon == std::string::npos || dot == std::string::npos) {
    throw Error(prefix + "expected '[train:|test:]section.key: value, value, ...'");
  }
  SweepAxis axis{role, name.substr(0, dot), name.substr(dot + 1), SplitCommaList(rest.substr(colon + 1))};
  const SectionSpec* section = schema.Find(axis.section);
  if (section == nullptr) {
    std::vector<std::string> names;
    for (const auto& spec : schema.sections()) names.push_back(spec.name);
    const std::string close = ClosestName(axis.section, names);
    throw Error(prefix + "unknown section [" + axis.section + "]" +
                (close.empty() ? "" : " (did you mean [" + close + "]?)"));
  }
  if (section->Find(axis.key) == nullptr) {
    std::vector<std::string> keys;
    for (const auto& key : section->keys) keys.push_back(key.key);
    const std::string close = ClosestName(axis.key, keys);
    throw Error(prefix + "unknown key '" + axis.key + "' in [" + axis.section + "]" +
                (close.empty() ? "" : " (did you mean '" + close + "'?)"));
  }
  if (StageOfSection(axis.section) < 0 || (axis.section == "run" && axis.key != "seed")) {
    throw Error(prefix + "[" + axis.section + "] " + axis.key +
                " reaches no stage of the sweep (simulate, calibrate, reconstruct, describe, "
                "train, evaluate)");
  }
  if (axis.Key() == "descriptor.views") {
    throw Error(prefix + "descriptor.views is chosen by [sweep] methods (" +
                sweep_detail::MethodNames() + ")");
  }
  if (axis.values.empty()) throw Error(prefix + "no values");
  for (const std::string& value : axis.values) {
    Config probe;
    probe.Set(axis.Key() + "=" + value);
    try {
      probe.Validate(schema);
    } catch (const Error& error) {
      throw Error(prefix + "value '" + value + "': " + error.what());
    }
  }
  return axis;
}

// Which axes move together: combine = zip puts all in one group, [sweep] zipped names one group;
// every other axis is a group of its own. The groups form a grid, the first outermost.
std::vector<int> AxisGroups(const std::vector<SweepAxis>& axes, const SweepOptions& options,
                            const std::string& where) {
  std::vector<int> group(axes.size(), -1);
  const std::vector<std::string> zipped = SplitCommaList(options.zipped);
  for (const std::string& name : zipped) {
    if (std::none_of(axes.begin(), axes.end(), [&](const SweepAxis& a) { return a.Name() == name; }))
      throw Error(where + ": [sweep] zipped: '" + name + "' is not one of the axes");
  }
  int next = 0, zipped_group = -1;
  for (size_t i = 0; i < axes.size(); ++i) {
    const bool together = options.combine == SweepCombine::kZip ||
                          std::find(zipped.begin(), zipped.end(), axes[i].Name()) != zipped.end();
    if (!together) {
      group[i] = next++;
      continue;
    }
    if (zipped_group < 0) zipped_group = next++;
    group[i] = zipped_group;
  }
  return group;
}

std::vector<std::vector<std::string>> Points(const std::vector<SweepAxis>& axes,
                                             const std::vector<int>& group, const std::string& where) {
  const int groups = axes.empty() ? 0 : *std::max_element(group.begin(), group.end()) + 1;
  std::vector<std::vector<std::string>> points = {std::vector<std::string>(axes.size())};
  for (int g = 0; g < groups; ++g) {
    std::vector<size_t> members;
    for (size_t i = 0; i < axes.size(); ++i)
      if (group[i] == g) members.push_back(i);
    const size_t count = axes[members.front()].values.size();
    std::set<std::vector<std::string>> seen;
    for (size_t value = 0; value < count; ++value) {
      std::vector<std::string> together;
      for (size_t i : members) {
        if (axes[i].values.size() != count) {
          throw Error(where + ": [sweep] axes " + axes[members.front()].Name() + " and " +
                      axes[i].Name() + " go together (zip) but have " + std::to_string(count) +
                      " and " + std::to_string(axes[i].values.size()) + " values");
        }
        together.push_back(axes[i].values[value]);
      }
      if (!seen.insert(together).second) {
        std::string text;
        for (size_t k = 0; k < members.size(); ++k)
          text += (k ? ", " : "") + axes[members[k]].Name() + " = " + together[k];
        throw Error(where + ": [sweep] " + text + " is given twice");
      }
    }
    std::vector<std::vector<std::string>> grown;
    for (const auto& point : points) {
      for (size_t value = 0; value < count; ++value) {
        grown.push_back(point);
        for (size_t i : members) grown.back()[i] = axes[i].values[value];
      }
    }
    points = std::move(grown);
  }
  return points;
}

}  // namespace

std::string SweepPlan::PointLabel(size_t point) const {
  std::string label;
  for (size_t i = 0; i < axes.size(); ++i)
    label += (i ? ", " : "") + axes[i].Name() + "=" + points[point][i];
  return label.empty() ? "base" : label;
}

bool SweepPlan::AxisApplies(size_t i, const SweepDataset& dataset) const {
  if (!axes[i].Reaches(dataset.train)) return false;
  const bool simulator = IsSimulatorSection(axes[i].section);
  return !(simulator && axes[i].role.empty() && dataset.train &&
           options.simulator_axes_on == SimulatorAxesOn::kTest);
}

Config SweepPlan::PointConfig(size_t point, const SweepDataset& dataset) const {
  Config config = dataset.Adopted() ? Config() : Config::Load(dataset.config_path);
  config.Merge(base);
  for (const std::string& assignment : dataset.train ? options.train_set : options.test_set)
    config.Set(assignment);
  for (size_t i = 0; i < axes.size(); ++i) {
    if (AxisApplies(i, dataset)) config.Set(axes[i].Key() + "=" + points[point][i]);
  }
  return config;
}

SweepPlan PlanSweep(const Config& config, const Schema& schema) {
  SweepPlan plan;
  plan.options = SweepOptionsBinding().Parse(config);
  const RunOptions run = RunOptionsBinding().Parse(config);
  plan.seed = static_cast<uint64_t>(run.seed);
  plan.threads = run.threads;
  for (const std::string& file : config.files()) plan.source += (plan.source.empty() ? "" : ", ") + file;
  plan.config_text = config.ToText({{"run", "threads"}});
  // Everything but [sweep] and [run] threads is the base every point starts from.
  std::vector<std::pair<std::string, std::string>> omit = {{"run", "threads"}};
  for (const auto& [key, value] : config.sections().count("sweep") ? config.sections().at("sweep")
                                                                   : std::map<std::string, ConfigValue>{})
    omit.emplace_back("sweep", key);
  plan.base = Config::FromText(config.ToText(omit), plan.source.empty() ? "config" : plan.source);

  auto where_of = [&](const std::string& key) {
    const ConfigValue* value = config.Find("sweep", key);
    return value != nullptr ? value->Where() : std::string("[sweep] defaults");
  };
  std::set<std::string> names;
  for (const std::string& text : plan.options.axis) {
    plan.axes.push_back(ParseAxis(text, where_of("axis"), schema));
    if (!names.insert(plan.axes.back().Name()).second)
      throw Error(where_of("axis") + ": [sweep] axis " + plan.axes.back().Name() + " is given twice");
  }
  plan.group = AxisGroups(plan.axes, plan.options, where_of("zipped"));
  plan.points = Points(plan.axes, plan.group, where_of("axis"));

  for (const std::string& method : SplitCommaList(plan.options.methods)) {
    if (sweep_detail::FindMethod(method) == nullptr) {
      throw Error(where_of("methods") + ": [sweep] methods: '" + method + "' is not one of " +
                  sweep_detail::MethodNames());
    }
    if (std::find(plan.methods.begin(), plan.methods.end(), method) == plan.methods.end())
      plan.methods.push_back(method);
  }
  if (plan.methods.empty()) throw Error(where_of("methods") + ": [sweep] methods: none given");

  std::set<std::string> dataset_names;
  auto add_dataset = [&](const std::string& path, bool train, const std::string& key) {
    const bool adopted = fs::path(path).extension() == ".h5";
    if (!fs::is_regular_file(path)) {
      throw Error(where_of(key) + ": [sweep] " + key + ": " + path + ": cannot open " +
                  (adopted ? "candidates store" : "config file"));
    }
    const std::string name = fs::path(path).stem().string();
    if (!dataset_names.insert(name).second)
      throw Error(where_of(key) + ": [sweep] " + key + ": two datasets are named '" + name + "'");
    SweepDataset dataset;
    dataset.name = name;
    dataset.train = train;
    if (adopted) {
      // Keyed on the bytes, not the path or the time: the same store anywhere reuses its nodes,
      // a store rewritten with other candidates does not.
      const std::string problem = StoreIntegrityProblem(path, /*absent_ok=*/false);
      if (!problem.empty()) throw Error(where_of(key) + ": [sweep] " + key + ": " + path + ": " + problem);
      dataset.candidates = path;
      dataset.content = Hex64(StableFileHash(path));
    } else {
      dataset.config_path = path;
    }
    plan.datasets.push_back(dataset);
  };
  add_dataset(plan.options.train, true, "train");
  for (const std::string& path : SplitCommaList(plan.options.test)) add_dataset(path, false, "test");

  for (const auto& [key, assignments] : {std::make_pair("train_set", plan.options.train_set),
                                         std::make_pair("test_set", plan.options.test_set)}) {
    for (const std::string& assignment : assignments) {
      Config probe;
      try {
        probe.Set(assignment);
        probe.Validate(schema);
      } catch (const Error& error) {
        throw Error(where_of(key) + ": [sweep] " + key + " '" + assignment + "': " + error.what());
      }
    }
  }
  // Recorded candidates cannot follow a key of the stages that made them.
  for (const SweepDataset& dataset : plan.datasets) {
    if (!dataset.Adopted()) continue;
    for (size_t i = 0; i < plan.axes.size(); ++i) {
      const std::string& section = plan.axes[i].section;
      if (plan.AxisApplies(i, dataset) && sweep_detail::MakesCandidates(section)) {
        throw Error(where_of("axis") + ": [sweep] axis " + plan.axes[i].Name() + " changes [" +
                    section + "], which the recorded candidates " + dataset.candidates +
                    " cannot follow (they are described as they are: sweep keys of [descriptor], "
                    "[scan_negatives], [svm] or [eval], or give the dataset's config)");
      }
    }
    for (const std::string& assignment : dataset.train ? plan.options.train_set : plan.options.test_set) {
      const std::string section = assignment.substr(0, assignment.find('.'));
      if (sweep_detail::MakesCandidates(section)) {
        const char* key = dataset.train ? "train_set" : "test_set";
        throw Error(where_of(key) + ": [sweep] " + key + " '" + assignment + "' changes [" + section +
                    "], which the recorded candidates " + dataset.candidates + " cannot follow");
      }
    }
  }
  // Every point's config of every dataset, before any work: cross-key checks included.
  for (size_t point = 0; point < plan.points.size(); ++point) {
    for (const SweepDataset& dataset : plan.datasets) {
      try {
        const Config point_config = plan.PointConfig(point, dataset);
        point_config.Validate(schema);
        if (const ConfigValue* views = point_config.Find("descriptor", "views")) {
          throw Error(views->Where() + ": [descriptor] views is chosen by [sweep] methods");
        }
      } catch (const Error& error) {
        throw Error("sweep point " + std::to_string(point + 1) + " (" + plan.PointLabel(point) +
                    "), dataset " + dataset.name + ": " + error.what());
      }
    }
  }
  return plan;
}

}  // namespace cylhon
