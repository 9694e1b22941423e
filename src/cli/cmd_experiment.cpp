// cylhon experiment NAME --out results/NAME: one paper table/figure (experiments/), or all of them.
#include "baselines/baseline_options.h"
#include "cli/command.h"
#include "experiments/experiment.h"

namespace cylhon::cli {
namespace {

int RunExperimentCommand(const CommandContext& context) {
  ExperimentContext experiment;
  experiment.name = RequiredArg(context, "name");
  experiment.out_dir = RequiredArg(context, "out");
  experiment.config = context.config;
  experiment.config_text = context.config_text;
  experiment.run = context.run;
  experiment.shard = context.shard;
  experiment.schema = context.schema;
  experiment.run_stage = RunThisProgram;
  RunExperiment(experiment.name, experiment);
  return 0;
}

std::string Usage() {
  std::string usage = "cylhon experiment NAME --out results/NAME [--config configs/experiments/NAME.ini]\n  NAME:";
  for (const auto& entry : Experiments()) usage += "\n    " + entry.name + "  " + entry.summary;
  return usage + "\n    all  every experiment, into <out>/<name>\n  --shard K/N computes every Nth sweep point into the caches"
                 " and writes nothing;\n  a run without --shard then writes the results from the caches.";
}

const bool kRegistered =
    RegisterCommand({"experiment", "run one paper table/figure (or all) into results/NAME", Usage(),
                     [](po::options_description& options) {
                       options.add_options()("name", po::value<std::string>(), "experiment name (or all)")(
                           "out", po::value<std::string>(), "output folder (results/NAME; results for all)");
                     },
                     {"name"}, true, RunExperimentCommand}) &&
    RegisterSection(ExperimentOptionsBinding().spec()) &&
    RegisterSection(BaselineOptionsBinding().spec());

}  // namespace
}  // namespace cylhon::cli
