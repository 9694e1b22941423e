// RunThisProgram: a stage as this executable, `cylhon <args>`, its output into a log (the sweep
// engine's nodes, and the experiments run on it).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "cli/command.h"
#include "core/error.h"
#include "core/log.h"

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

}  // namespace

void RunThisProgram(const std::vector<std::string>& args, const std::string& log_path) {
  std::vector<std::string> full = {"cylhon"};
  full.insert(full.end(), args.begin(), args.end());
  spdlog::info("run: {}", Quoted(args));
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
  if (error != 0) throw Error("cannot start " + Quoted(args) + ": " + std::strerror(error));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("lost " + Quoted(args) + ": " + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  const std::string how = WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                            : "signal " + std::to_string(WTERMSIG(status));
  throw Error(Quoted(args) + " failed (" + how + "): " + LastLine(log_path) +
              " (whole output: " + log_path + ")");
}

}  // namespace cylhon::cli
