// The stage graph of a sweep point: nodes keyed on their options, inputs and code; run once each.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/atomic_file.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/text.h"
#include "core/version.h"
#include "sweep/stage_graph.h"

namespace cylhon {
namespace sweep_detail {
namespace {

namespace fs = std::filesystem;

// The config text a stage sees: [run] seed and the sections of this stage and every earlier one;
// without [descriptor] for a baseline's nodes (ESF and VFH read none of it, so a descriptor axis
// leaves them cached); without the sections of simulate, calibrate and reconstruct for adopted
// candidates (they were made already: those keys change nothing).
std::string StageConfigText(const Config& config, int stage, bool baseline, bool adopted) {
  std::vector<std::pair<std::string, std::string>> omit;
  for (const auto& [section, keys] : config.sections()) {
    const int owner = StageOfSection(section);
    for (const auto& [key, value] : keys) {
      if (owner < 0 || owner > stage || (section == "run" && key != "seed") ||
          (baseline && section == "descriptor") ||
          (adopted && MakesCandidates(section)))
        omit.emplace_back(section, key);
    }
  }
  return config.ToText(omit);
}

// "esf" / "vfh" for what those methods describe (describe --baseline), else "".
std::string BaselineOf(const std::string& views) {
  return views == "esf" || views == "vfh" ? views : "";
}

int StageIndex(const std::string& name) {
  const auto& stages = GraphStages();
  for (size_t i = 0; i < stages.size(); ++i)
    if (stages[i].name == name) return static_cast<int>(i);
  CYLHON_CHECK(false);
  return -1;
}

// A node of `stage` named `name` whose output depends on `config`'s sections up to the stage and on
// the parents' records.
// `baseline` (esf, vfh) is named in the record of a baseline's describe, train and evaluate nodes;
// "" for the cylindrical descriptor's.
Node MakeNode(const SweepPlan& plan, const std::string& stage, const std::string& name,
              const Config& config, const std::vector<const Node*>& parents,
              const std::string& baseline = "") {
  Node node;
  node.stage = stage;
  const bool adopted = std::any_of(parents.begin(), parents.end(),
                                   [](const Node* parent) { return parent->adopted_chain; });
  node.adopted_chain = adopted;
  node.config_text = StageConfigText(config, StageIndex(stage), !baseline.empty(), adopted);
  node.record = "stage = " + stage + "\ncode = cylhon " + Version() + " commit " + GitCommit() +
                (baseline.empty() ? "" : "\nbaseline = " + baseline) + "\n[options]\n" +
                node.config_text + "[parents]\n";
  for (const Node* parent : parents) node.record += parent->stage + " = " + parent->dir + "\n";
  // The parents' directories are named by their own hashes: the record covers the whole chain.
  node.dir = plan.options.work_dir + "/" + stage + "/" + name + "-" + Hex64(StableHash(node.record));
  return node;
}

// The reconstruct node of recorded candidates: never run, its output the store itself, keyed on
// the store's bytes.
Node AdoptedNode(const SweepPlan& plan, const SweepDataset& dataset) {
  Node node;
  node.stage = "reconstruct";
  node.adopted = dataset.candidates;
  node.adopted_chain = true;
  node.record = "stage = reconstruct\nadopted = recorded candidates, content hash " + dataset.content + "\n";
  node.dir = plan.options.work_dir + "/reconstruct/" + dataset.name + "-" + Hex64(StableHash(node.record));
  return node;
}

}  // namespace

std::string Node::Output() const {
  if (!adopted.empty()) return adopted;
  if (stage == "simulate") return dir + "/recording";
  if (stage == "calibrate") return dir + "/calibration.yml";
  if (stage == "reconstruct") return dir + "/candidates.h5";
  if (stage == "describe") return dir + "/descriptors.h5";
  if (stage == "train") return dir + "/model.svm";
  return dir + "/scores.h5";
}

std::vector<std::string> ViewsNeeded(const SweepPlan& plan) {
  std::vector<std::string> views;
  for (const char* kind : {"cpc", "single", "esf", "vfh"}) {
    for (const std::string& method : plan.methods) {
      if (ViewsOfMethod(method) == kind) {
        views.push_back(kind);
        break;
      }
    }
  }
  return views;
}

std::vector<Node> PointNodes(const SweepPlan& plan, size_t point) {
  std::vector<Node> nodes;
  // Per dataset 3 + one describe per kind of views, one training and one evaluation per test set
  // for each: reserved, so no reallocation (parents are references).
  const size_t kinds = ViewsNeeded(plan).size();
  const size_t reserved = plan.datasets.size() * (3 + kinds) + kinds * plan.datasets.size();
  nodes.reserve(reserved);
  std::vector<std::vector<size_t>> described(plan.datasets.size());  // per dataset, per views
  std::vector<Config> configs;
  for (size_t d = 0; d < plan.datasets.size(); ++d) {
    const SweepDataset& dataset = plan.datasets[d];
    configs.push_back(plan.PointConfig(point, dataset));
    const Config& config = configs.back();
    if (dataset.Adopted()) {
      nodes.push_back(AdoptedNode(plan, dataset));
    } else {
      nodes.push_back(MakeNode(plan, "simulate", dataset.name, config, {}));
      nodes.back().args = {"simulate", "--out", nodes.back().Output()};
      const Node& simulated = nodes.back();
      nodes.push_back(MakeNode(plan, "calibrate", dataset.name, config, {&simulated}));
      nodes.back().args = {"calibrate", "--recording", simulated.Output(), "--out", nodes.back().Output()};
      const Node& calibrated = nodes.back();
      nodes.push_back(MakeNode(plan, "reconstruct", dataset.name, config, {&calibrated, &simulated}));
      nodes.back().args = {"reconstruct", "--recording", simulated.Output(), "--calibration",
                           calibrated.Output(), "--out", nodes.back().Output()};
    }
    const size_t reconstructed = nodes.size() - 1;
    for (const std::string& views : ViewsNeeded(plan)) {
      Config with_views = config;
      if (BaselineOf(views).empty()) with_views.Set("descriptor.views=" + views);
      nodes.push_back(MakeNode(plan, "describe", dataset.name + "-" + views, with_views,
                               {&nodes[reconstructed]}, BaselineOf(views)));
      nodes.back().args = {"describe", "--candidates", nodes[reconstructed].Output(), "--out",
                           nodes.back().Output()};
      if (!BaselineOf(views).empty())
        nodes.back().args.insert(nodes.back().args.end(), {"--baseline", views});
      described[d].push_back(nodes.size() - 1);
    }
  }
  const std::vector<std::string> views = ViewsNeeded(plan);
  std::vector<size_t> trained;
  for (size_t v = 0; v < views.size(); ++v) {
    const Node& descriptors = nodes[described[0][v]];
    nodes.push_back(MakeNode(plan, "train", plan.datasets[0].name + "-" + views[v], configs[0],
                             {&descriptors}, BaselineOf(views[v])));
    nodes.back().args = {"train", "--descriptors", descriptors.Output(), "--out", nodes.back().Output()};
    trained.push_back(nodes.size() - 1);
  }
  for (size_t v = 0; v < views.size(); ++v) {
    for (size_t d = 1; d < plan.datasets.size(); ++d) {
      const Node& model = nodes[trained[v]];
      const Node& descriptors = nodes[described[d][v]];
      nodes.push_back(MakeNode(plan, "evaluate", plan.datasets[d].name + "-" + views[v], configs[d],
                               {&model, &descriptors}, BaselineOf(views[v])));
      nodes.back().args = {"evaluate", "--model", model.Output(), "--descriptors",
                           descriptors.Output(), "--out", nodes.back().Output()};
    }
  }
  CYLHON_CHECK(nodes.size() <= reserved);
  return nodes;
}

const Node& EvaluateNode(const SweepPlan& plan, const std::vector<Node>& nodes,
                         const std::string& views, const std::string& dataset) {
  const std::vector<std::string> all_views = ViewsNeeded(plan);
  const size_t tests = plan.datasets.size() - 1;
  const size_t first = nodes.size() - all_views.size() * tests;
  for (size_t v = 0; v < all_views.size(); ++v) {
    for (size_t d = 1; d < plan.datasets.size(); ++d) {
      if (all_views[v] == views && plan.datasets[d].name == dataset)
        return nodes[first + v * tests + (d - 1)];
    }
  }
  CYLHON_CHECK(false);
  return nodes.front();
}

bool NodeDone(const Node& node) {
  if (!node.adopted.empty()) return true;  // PlanSweep read it whole
  const std::string path = node.dir + "/node.ini";
  if (!fs::exists(path)) return false;
  try {
    return ReadTextFile(path) == node.record;
  } catch (const Error&) {
    return false;
  }
}

namespace {

// Holds an exclusive lock on <dir>.lock while it lives: racing processes run a node one at a time.
class NodeLock {
 public:
  explicit NodeLock(const std::string& dir) {
    const std::string path = dir + ".lock";
    EnsureParentDirectory(path);
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(path + ": cannot open the node's lock file");
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno != EINTR) throw Error(path + ": cannot lock the node");
    }
  }
  ~NodeLock() { ::close(fd_); }
  NodeLock(const NodeLock&) = delete;
  NodeLock& operator=(const NodeLock&) = delete;

 private:
  int fd_ = -1;
};

// Runs the node unless its record says it is done; counts either way.
void EnsureNode(const SweepPlan& plan, const Node& node, const StageRunner& run_stage,
                SweepRuns* runs) {
  if (!node.adopted.empty()) return;  // recorded candidates: nothing to run, nothing to count
  if (NodeDone(node)) {
    ++runs->cached[node.stage];
    return;
  }
  NodeLock lock(node.dir);
  if (NodeDone(node)) {  // another process finished it while this one waited
    ++runs->cached[node.stage];
    return;
  }
  // Whatever is there is an unfinished run's (killed before its record): start the node afresh.
  fs::remove_all(node.dir);
  fs::create_directories(node.dir);
  WriteTextFileAtomically(node.dir + "/config.ini", node.config_text);
  std::vector<std::string> args = node.args;
  args.insert(args.begin() + 1, {"--config", node.dir + "/config.ini", "--threads",
                                 std::to_string(plan.threads)});
  const auto start = std::chrono::steady_clock::now();
  run_stage(args, node.dir + "/stage.log");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Measured, so outside the record: the cost column of cost.csv, never a key.
  WriteTextFileAtomically(node.dir + "/seconds.txt", std::to_string(seconds) + "\n");
  WriteTextFileAtomically(node.dir + "/node.ini", node.record);
  ++runs->ran[node.stage];
}

}  // namespace
}  // namespace sweep_detail

std::string SweepRuns::Summary() const {
  auto list = [](const std::map<std::string, int>& counts) {
    std::string text;
    for (const auto& stage : sweep_detail::GraphStages()) {
      const auto it = counts.find(stage.name);
      text += (text.empty() ? "" : ", ") + stage.name + " " +
              std::to_string(it == counts.end() ? 0 : it->second);
    }
    return text;
  };
  return "stage runs: " + list(ran) + "; cached: " + list(cached);
}

SweepRuns PendingNodes(const SweepPlan& plan) {
  SweepRuns pending;
  std::set<std::string> seen;
  for (size_t point = 0; point < plan.points.size(); ++point) {
    for (const sweep_detail::Node& node : sweep_detail::PointNodes(plan, point)) {
      if (!node.adopted.empty() || !seen.insert(node.dir).second) continue;
      ++(sweep_detail::NodeDone(node) ? pending.cached : pending.ran)[node.stage];
    }
  }
  return pending;
}

SweepRuns RunSweepStages(const SweepPlan& plan, const StageRunner& run_stage, const Shard& shard) {
  SweepRuns runs;
  size_t owned = 0;
  for (size_t point = 0; point < plan.points.size(); ++point) owned += shard.Owns(point) ? 1 : 0;
  size_t done = 0;
  for (size_t point = 0; point < plan.points.size(); ++point) {
    if (!shard.Owns(point)) continue;
    ++done;
    spdlog::info("sweep point {}/{} ({} of this shard's {}): {}", point + 1, plan.points.size(), done,
                 owned, plan.PointLabel(point));
    for (const sweep_detail::Node& node : sweep_detail::PointNodes(plan, point))
      sweep_detail::EnsureNode(plan, node, run_stage, &runs);
  }
  return runs;
}

}  // namespace cylhon
