// cylhon sweep --config configs/sweeps/NAME.ini --out results/NAME [--shard K/N]: ablations over any
// key of any stage (src/sweep/sweep.h). Each stage of a node runs as this same binary, `cylhon <stage>`,
// so a node is exactly what a user gets from the command line it logs; the stage's own output goes
// to <node>/stage.log.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "cli/command.h"
#include "core/log.h"
#include "sweep/sweep.h"

extern char** environ;

namespace cylhon::cli {
namespace {

std::string Quoted(const std::vector<std::string>& args) {
  std::string text = "cylhon";
  for (const std::string& arg : args) {
    const bool plain = arg.find_first_of(" \t'\"$") == std::string::npos && !arg.empty();
    text += " " + (plain ? arg : "'" + arg + "'");
  }
  return text;
}

// The last non-empty line of a stage's log: its error message, for the sweep's own.
std::string LastLine(const std::string& path) {
  std::ifstream log(path);
  std::string line, last;
  while (std::getline(log, line)) {
    if (line.find_first_not_of(" \t") != std::string::npos) last = line;
  }
  return last;
}

// Runs `cylhon <args>` (this executable) with its output in `log_path`, and waits; a failure names
// the command line, the stage's last line and the log.
void RunStage(const std::vector<std::string>& args, const std::string& log_path) {
  std::vector<std::string> full = {"cylhon"};
  full.insert(full.end(), args.begin(), args.end());
  spdlog::info("sweep: {}", Quoted(args));
  std::vector<char*> argv;
  for (std::string& arg : full) argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw Error("sweep: cannot start " + Quoted(args) + ": " + std::strerror(error));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("sweep: lost " + Quoted(args) + ": " + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  const std::string how = WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                            : "signal " + std::to_string(WTERMSIG(status));
  throw Error("sweep: " + Quoted(args) + " failed (" + how + "): " + LastLine(log_path) +
              " (whole output: " + log_path + ")");
}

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
  const SweepRuns runs = RunSweepStages(plan, RunStage, context.shard);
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
         "  computes nothing, and a killed one resumes. --shard K/N computes every Nth point and\n"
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
