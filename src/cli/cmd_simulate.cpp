// cylhon simulate --config configs/datasets/NAME.ini --out DIR: writes a simulated multi-Kinect
// recording (DESIGN §4.3). Shardable: --shard K/N writes the sessions K owns into the same DIR.
#include <string>

#include "cli/command.h"
#include "core/log.h"
#include "core/version.h"
#include "sim/simulate.h"

namespace cylhon::cli {
namespace {

int RunSimulate(const CommandContext& context) {
  const std::string out = RequiredArg(context, "out");
  const SimulateOptions options = ParseSimulateOptions(context.config);
  std::string provenance = std::string("cylhon ") + Version() + " (" + GitCommit() +
                           ") simulate; dataset " + options.dataset.name + "; seed " +
                           std::to_string(context.run.seed);
  for (const std::string& file : context.config.files()) provenance += "; config " + file;
  spdlog::info("simulate {}: {} human + {} object captures -> {}", options.dataset.name,
               options.dataset.human_captures, options.dataset.object_captures, out);
  Simulate(options, out, static_cast<uint64_t>(context.run.seed), context.shard, provenance,
           context.run.threads);
  spdlog::info("simulate {}: wrote {}", options.dataset.name, out);
  return 0;
}

const bool kRegistered =
    RegisterCommand({"simulate", "write a simulated multi-Kinect recording (ONI + PCD, labels, calibration)",
                     "cylhon simulate --config configs/datasets/NAME.ini --out DIR [--shard K/N]",
                     [](po::options_description& options) {
                       options.add_options()("out", po::value<std::string>(),
                                             "the recording folder to write");
                     },
                     {}, true, RunSimulate}) &&
    RegisterSection(DatasetOptionsBinding().spec()) && RegisterSection(SceneOptionsBinding().spec()) &&
    RegisterSection(PlatformOptionsBinding().spec()) && RegisterSection(KinectOptionsBinding().spec()) &&
    RegisterSection(CalibrationTargetOptionsBinding().spec());

}  // namespace
}  // namespace cylhon::cli
