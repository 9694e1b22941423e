#include "experiments/on_engine.h"

#include <cstdio>
#include <sstream>

#include "classify/scores_store.h"
#include "core/log.h"
#include "sweep/stage_graph.h"

namespace cylhon {

SweepPlan PlanOnEngine(const ExperimentContext& context, const ExperimentSetup& setup,
                       const std::string& axis, const std::string& methods, const SvmOptions& svm) {
  CYLHON_CHECK(context.schema != nullptr);
  std::vector<std::pair<std::string, std::string>> omit;
  for (const auto& [section, keys] : context.config.sections()) {
    if (section == "svm" || section == "eval") continue;
    for (const auto& entry : keys) omit.emplace_back(section, entry.first);
  }
  // [descriptor] spelled out whole (every key, defaults too, but views): a node is keyed on its
  // config's text, so Fig. 9's point at the configured radius, Fig. 10's at the configured
  // polyhedron and Fig. 11's CPC are one node whichever key the axis sets.
  std::string descriptor = "[descriptor]\n";
  std::istringstream lines(DescriptorOptionsBinding().Format(setup.descriptor));
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("views =", 0) != 0) descriptor += line + "\n";
  std::string tests;
  for (const std::string& split : SplitCommaList(setup.experiment.test_datasets))
    tests += (tests.empty() ? "" : ", ") + CandidatesPath(setup.experiment, split);
  const std::string text =
      "[run]\nseed = " + std::to_string(context.run.seed) +
      "\nthreads = " + std::to_string(context.run.threads) + "\n[sweep]\n" +
      (axis.empty() ? "" : "axis = " + axis + "\n") +
      "train = " + CandidatesPath(setup.experiment, setup.experiment.train_dataset) +
      "\ntest = " + tests + "\nmethods = " + methods + "\nwork_dir = " + setup.experiment.work_dir +
      "/nodes\nplot = false\n" + descriptor + context.config.ToText(omit);
  Config config = Config::FromText(text, context.name + " (its sweep on the engine)");
  // C and γ to the last bit: %.17g reads back as the same double.
  char c[40], gamma[40];
  std::snprintf(c, sizeof(c), "%.17g", svm.c);
  std::snprintf(gamma, sizeof(gamma), "%.17g", svm.gamma);
  config.Set("svm.grid_search=false");
  config.Set(std::string("svm.c=") + c);
  config.Set(std::string("svm.gamma=") + gamma);
  return PlanSweep(config, *context.schema);
}

bool RunOnEngine(const ExperimentContext& context, const SweepPlan& plan) {
  const SweepRuns runs = RunSweepStages(plan, context.run_stage, context.shard);
  spdlog::info("{}: {}", context.name, runs.Summary());
  if (context.shard.IsWhole()) return true;
  spdlog::info("{} shard {}: its sweep points are in {}; run without --shard to write {}",
               context.name, context.shard.ToString(), plan.options.work_dir, context.out_dir);
  return false;
}

std::vector<CandidateScore> EngineScores(const SweepPlan& plan, size_t point, const std::string& views,
                                         const std::string& split) {
  const std::vector<sweep_detail::Node> nodes = sweep_detail::PointNodes(plan, point);
  return ReadScores(sweep_detail::EvaluateNode(plan, nodes, views, split).Output()).scores;
}

}  // namespace cylhon
