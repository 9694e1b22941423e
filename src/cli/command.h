// The subcommand table. Each src/cli/cmd_<name>.cpp registers one command (a thin layer over a stage's
// library function) and the config sections it brings; main.cpp lists every subcommand of DESIGN §7 and
// says "not built yet" (exit 2) for one with no registration.
#pragma once

#include <boost/program_options.hpp>
#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/run_options.h"

namespace cylhon::cli {

namespace po = boost::program_options;

/// \brief What a command's run function gets: parsed arguments and the validated config.
struct CommandContext {
  po::variables_map args;
  Config config;          // --config file(s) + --set overrides, validated against the whole schema
  std::string config_text;  // the effective config as text (for provenance)
  RunOptions run;
  Shard shard;
  const Schema* schema = nullptr;
  std::string name;       // the subcommand
};

struct Command {
  std::string name;
  std::string summary;  // one line for `cylhon --help`
  std::string usage;    // the synopsis line(s) for `cylhon NAME --help`
  std::function<void(po::options_description&)> add_options;
  std::vector<std::string> positional;  // option names taking positional arguments (last one repeats)
  bool shardable = false;               // accepts --shard K/N
  std::function<int(const CommandContext&)> run;
};

/// \brief Registers a command (called from a static initialiser in cmd_<name>.cpp).
bool RegisterCommand(Command command);
const Command* FindCommand(const std::string& name);
/// \brief Registers a config section (each section once, by the command file that owns the stage).
bool RegisterSection(const SectionSpec& section);
/// \brief Every registered section, [run] first.
const Schema& FullSchema();

/// \brief What determines a batch stage's output: the bytes of its input files, the validated config
/// text and the code (version + git commit: the defaults of unset keys and the algorithms live there,
/// so a rebuilt cylhon recomputes rather than trusting an output of other code; the shard is the
/// output's own "shard" attribute). Stored as the "inputs_hash" attribute.
std::string InputsHash(const CommandContext& context, const std::vector<std::string>& input_files);
/// \brief True when `out_path` is a complete cylhon store of this shard whose "inputs_hash" is `hash`:
/// rerunning the stage would write the same bytes, so it is skipped (logged).
bool OutputUpToDate(const CommandContext& context, const std::string& out_path, const std::string& hash);

/// \brief Runs `cylhon <args>` (this executable) with its stdout and stderr into `log_path`, and
/// waits; throws cylhon::Error naming the command line, the stage's last line and the log when it
/// fails. The sweep engine's StageRunner.
void RunThisProgram(const std::vector<std::string>& args, const std::string& log_path);

/// \brief The required string argument `name`; throws UsageError naming it when absent.
std::string RequiredArg(const CommandContext& context, const std::string& name);

}  // namespace cylhon::cli
