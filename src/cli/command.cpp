#include "cli/command.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "core/log.h"
#include "core/rng.h"
#include "core/text.h"
#include "core/version.h"
#include "io/stores.h"

namespace cylhon::cli {
namespace {

std::map<std::string, Command>& Commands() {
  static std::map<std::string, Command> commands;
  return commands;
}

std::vector<SectionSpec>& Sections() {
  static std::vector<SectionSpec> sections;
  return sections;
}

}  // namespace

bool RegisterCommand(Command command) {
  CYLHON_CHECK(Commands().count(command.name) == 0);
  Commands().emplace(command.name, std::move(command));
  return true;
}

const Command* FindCommand(const std::string& name) {
  const auto it = Commands().find(name);
  return it == Commands().end() ? nullptr : &it->second;
}

bool RegisterSection(const SectionSpec& section) {
  Sections().push_back(section);
  return true;
}

const Schema& FullSchema() {
  static const std::unique_ptr<Schema> schema = [] {
    auto built = std::make_unique<Schema>();
    built->Add(RunOptionsBinding().spec());
    for (const auto& section : Sections()) built->Add(section);
    return built;
  }();
  return *schema;
}

std::string InputsHash(const CommandContext& context, const std::vector<std::string>& input_files) {
  uint64_t hash = StableHash(context.config_text);
  hash = StableHash(std::string(Version()) + " " + GitCommit(), hash);
  for (const auto& path : input_files) hash = StableFileHash(path, hash);
  return Hex64(hash);
}

bool OutputUpToDate(const CommandContext& context, const std::string& out_path, const std::string& hash) {
  if (!std::filesystem::exists(out_path)) return false;
  // A store is reused only when it is whole (its integrity record matches), made from the same
  // inputs and options (inputs_hash) by this code version; anything else is named and recomputed.
  const std::string problem = StoreIntegrityProblem(out_path, /*absent_ok=*/false);
  if (!problem.empty()) {
    spdlog::warn("{}: damaged ({}): recomputed", out_path, problem);
    return false;
  }
  try {
    const StoreAttributes attributes = ReadStoreAttributes(out_path);
    const auto stored = attributes.find("inputs_hash");
    const auto shard = attributes.find("shard");
    const auto commit = attributes.find("git_commit");
    if (commit != attributes.end() && commit->second != GitCommit()) {
      spdlog::warn("{}: written by cylhon commit {}, this is commit {}: recomputed", out_path,
                   commit->second, GitCommit());
      return false;
    }
    if (stored == attributes.end() || stored->second != hash) {
      spdlog::warn("{}: made from other inputs or options: recomputed", out_path);
      return false;
    }
    if (shard != attributes.end() && shard->second != context.shard.ToString()) return false;
  } catch (const Error& error) {
    spdlog::warn("{}: unreadable ({}): recomputed", out_path, error.what());
    return false;
  }
  spdlog::info("{}: up to date (same inputs and options), skipped", out_path);
  return true;
}

std::string RequiredArg(const CommandContext& context, const std::string& name) {
  if (!context.args.count(name) || context.args[name].as<std::string>().empty()) {
    throw UsageError("cylhon " + context.name + ": --" + name + " is required (see cylhon " +
                     context.name + " --help)");
  }
  return context.args[name].as<std::string>();
}

}  // namespace cylhon::cli
