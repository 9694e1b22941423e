// cylhon sweep --config configs/sweeps/NAME.ini --out results/NAME [--shard K/N]: ablations over any
// key of any stage (src/sweep/sweep.h). Each stage of a node runs as this same binary, `cylhon <stage>`,
// so a node is exactly what a user gets from the command line it logs; the stage's own output goes
// to <node>/stage.log.
#include "cli/command.h"
#include "core/log.h"
#include "sweep/sweep.h"

namespace cylhon::cli {
namespace {

int RunSweep(const CommandContext& context) {
  const std::string out_dir = RequiredArg(context, "out");
  // Every axis, dataset and point is checked before any work or any output.
  const SweepPlan plan = PlanSweep(context.config, *context.schema);
  spdlog::info("sweep {}: {} point(s) x {} method(s) x {} test set(s); nodes under {}", plan.source,
               plan.points.size(), plan.methods.size(), plan.datasets.size() - 1,
               plan.options.work_dir);
  if (context.args.count("plan")) {
    // For a user (and submit_sweep.sh): what a run would do, and nothing done.
    std::printf("points: %zu\n", plan.points.size());
    for (size_t point = 0; point < plan.points.size(); ++point)
      std::printf("  %zu: %s\n", point + 1, plan.PointLabel(point).c_str());
    const SweepRuns pending = PendingNodes(plan);
    std::printf("nodes to compute: %s\n",
                pending.Summary().substr(std::string("stage runs: ").size()).c_str());
    return 0;
  }
  const SweepRuns runs = RunSweepStages(plan, RunThisProgram, context.shard);
  spdlog::info("sweep: {}", runs.Summary());
  std::printf("sweep: %s\n", runs.Summary().c_str());
  if (!context.shard.IsWhole()) {
    spdlog::info("sweep shard {}: its points are in {}; run without --shard to write {}",
                 context.shard.ToString(), plan.options.work_dir, out_dir);
    return 0;
  }
  WriteSweepResults(plan, out_dir);
  std::printf("sweep -> %s/metrics.csv\n", out_dir.c_str());
  return 0;
}

const bool kRegistered =
    RegisterCommand(
        {"sweep", "ablations over any config key of any stage, cached per stage (results/NAME)",
         "cylhon sweep --config configs/sweeps/NAME.ini --out results/NAME [--shard K/N]\n"
         "  [sweep] axis = section.key: v1, v2, ...  (repeatable: several axes form a grid, or a zip)\n"
         "  Each point runs simulate -> calibrate -> reconstruct -> describe -> train -> evaluate,\n"
         "  every node cached under [sweep] work_dir by its options, inputs and code: a second run\n"
         "  computes nothing, and a killed one resumes. [sweep] train / test take dataset configs,\n"
         "  or recorded candidates (candidates.h5: describe -> train -> evaluate only).\n"
         "  --shard K/N computes every Nth point and\n"
         "  writes nothing; a run without --shard then writes metrics.csv, table.md and plot.png.",
         [](po::options_description& options) {
           options.add_options()("out", po::value<std::string>(),
                                 "output folder (results/NAME): metrics.csv, table.md, plot.png")(
               "plan", "print the points and the nodes still to compute; run nothing");
         },
         {},
         true,
         RunSweep}) &&
    RegisterSection(SweepOptionsBinding().spec());

}  // namespace
}  // namespace cylhon::cli
