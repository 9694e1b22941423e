#include "cli/command.h"

#include <map>
#include <memory>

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

std::string RequiredArg(const CommandContext& context, const std::string& name) {
  if (!context.args.count(name) || context.args[name].as<std::string>().empty()) {
    throw UsageError("cylhon " + context.name + ": --" + name + " is required (see cylhon " +
                     context.name + " --help)");
  }
  return context.args[name].as<std::string>();
}

}  // namespace cylhon::cli
