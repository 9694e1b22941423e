// cylhon: the only code that sees argv. Parses the common options, loads and validates the whole
// config before any work, then hands over to the subcommand's library-backed run function.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "core/memory.h"
#include "core/termination.h"
#include "core/version.h"

namespace cylhon::cli {
namespace {

// Every subcommand of DESIGN §7, in the order a run uses them.
struct Listed {
  const char* name;
  const char* summary;
};
const std::vector<Listed> kListed = {
    {"simulate", "write a simulated multi-Kinect recording (ONI + PCD, labels, calibration)"},
    {"calibrate", "refine every Kinect's extrinsics with Ceres (calibration.yml)"},
    {"import", "a recording folder from your own ONI/PCD captures (no labels needed)"},
    {"reconstruct", "recording -> complete point cloud -> candidates.h5"},
    {"describe", "candidates.h5 -> cylindrical HON descriptors (descriptors.h5)"},
    {"train", "descriptors.h5 -> libsvm model"},
    {"evaluate", "score descriptors with a model; print P/R/F and AUC (scores.h5)"},
    {"mine", "hard negatives: a model's false detections in rooms -> training rows"},
    {"experiment", "run one paper table/figure (or all) into results/NAME"},
    {"sweep", "ablations over any config key of any stage, cached per stage (results/NAME)"},
    {"detect", "where the people are in every frame of a recording (detections.csv)"},
    {"merge", "join shard stores into one"},
    {"info", "summarise a recording folder or a cylhon .h5 store"},
};

po::options_description CommonOptions() {
  po::options_description common("Common options");
  common.add_options()("help,h", "show this help")(
      "config", po::value<std::vector<std::string>>()->composing(),
      "INI config file (repeatable; later files win); sections map onto stage options")(
      "set", po::value<std::vector<std::string>>()->composing(),
      "override one key: --set section.key=value (repeatable; wins over files)")(
      "seed", po::value<int>(), "shorthand for --set run.seed=N")(
      "threads", po::value<int>(), "shorthand for --set run.threads=N")(
      "quiet,q", "warnings and errors only")(
      "verbose,v", "also debug lines: why each frame, cluster or sample was kept or dropped");
  return common;
}

void PrintToolHelp() {
  std::printf(
      "cylhon %s (%s): CYLindrical Histogram of Oriented Normals — human classification from complete\n"
      "point clouds of a multi-Kinect platform (Essmaeel, Migniot & Dipanda, VISAPP 2016).\n\n"
      "usage: cylhon <subcommand> [options]    cylhon <subcommand> --help    cylhon --version\n\n"
      "subcommands:\n",
      Version(), GitCommit());
  for (const auto& listed : kListed) {
    const bool built = FindCommand(listed.name) != nullptr;
    std::printf("  %-12s %s%s\n", listed.name, listed.summary,
                built ? "" : " [not built yet]");
  }
  std::printf(
      "\ncommon options: --config FILE, --set section.key=value, --seed N, --threads N, --quiet,\n"
      "--verbose, "
      "--shard K/N (batch stages). Exit status: 0 success, 1 user error (bad file, key or value), 2 bad\n"
      "usage or a stage not built yet. `cylhon --print-default-config` prints every config key.\n");
}

int RunCommand(const Command& command, int argc, char** argv) {
  po::options_description own(command.name + " options");
  if (command.add_options) command.add_options(own);
  if (command.shardable) {
    own.add_options()("shard", po::value<std::string>()->default_value("1/1"),
                      "do shard K of N of the work (1 <= K <= N)");
  }
  po::options_description all;
  all.add(own).add(CommonOptions());
  po::positional_options_description positional;
  for (size_t i = 0; i < command.positional.size(); ++i) {
    positional.add(command.positional[i].c_str(), i + 1 == command.positional.size() ? -1 : 1);
  }
  CommandContext context;
  context.name = command.name;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(),
              context.args);
    po::notify(context.args);
  } catch (const po::error& error) {
    throw UsageError("cylhon " + command.name + ": " + error.what() + " (see cylhon " + command.name +
                     " --help)");
  }
  if (context.args.count("help")) {
    std::cout << "usage: " << command.usage << "\n\n" << command.summary << "\n\n" << all << "\n";
    return 0;
  }
  InitLogging(context.args.count("quiet") > 0, context.args.count("verbose") > 0);
  InstallTerminationHandler("cylhon " + command.name);

  // The whole config is validated before any work starts (every section, not only this stage's).
  if (context.args.count("config")) {
    for (const auto& path : context.args["config"].as<std::vector<std::string>>()) {
      context.config.Merge(Config::Load(path));
    }
  }
  if (context.args.count("set")) {
    for (const auto& assignment : context.args["set"].as<std::vector<std::string>>()) {
      context.config.Set(assignment);
    }
  }
  if (context.args.count("seed")) context.config.Set("run.seed=" + std::to_string(context.args["seed"].as<int>()));
  if (context.args.count("threads")) {
    context.config.Set("run.threads=" + std::to_string(context.args["threads"].as<int>()));
  }
  context.schema = &FullSchema();
  context.config.Validate(*context.schema);
  // Provenance: what determines the outputs. [run] threads does not (outputs are the same bytes for
  // any thread count), so it is left out and a store does not change with --threads.
  context.config_text = context.config.ToText({{"run", "threads"}});
  context.run = RunOptionsBinding().Parse(context.config);
  if (command.shardable) context.shard = Shard::Parse(context.args["shard"].as<std::string>());
  return command.run(context);
}

int Main(int argc, char** argv) {
  if (argc < 2) {
    PrintToolHelp();
    return 2;
  }
  const std::string first = argv[1];
  if (first == "--help" || first == "-h" || first == "help") {
    PrintToolHelp();
    return 0;
  }
  if (first == "--version") {
    std::printf("cylhon %s (commit %s)\n", Version(), GitCommit());
    return 0;
  }
  if (first == "--print-default-config") {
    std::fputs(FullSchema().DefaultIni().c_str(), stdout);
    return 0;
  }
  for (const auto& listed : kListed) {
    if (first != listed.name) continue;
    const Command* command = FindCommand(listed.name);
    if (command == nullptr) {
      throw NotBuiltError(std::string("cylhon ") + listed.name + ": this stage is not built yet");
    }
    return RunCommand(*command, argc - 1, argv + 1);
  }
  throw UsageError("cylhon: unknown subcommand '" + first + "' (see cylhon --help)");
}

}  // namespace
}  // namespace cylhon::cli

int main(int argc, char** argv) {
  cylhon::KeepFreedMemoryForReuse();
  try {
    return cylhon::cli::Main(argc, argv);
  } catch (const cylhon::UsageError& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 2;
  } catch (const cylhon::Error& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& error) {
    // Folder creation and renames: name the path first, then the cause as our own errors do.
    std::fprintf(stderr, "error: %s: %s\n", error.path1().c_str(),
                 cylhon::WriteFailureCause(error.path1().string(), error.code().value()).c_str());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 1;
  }
}
