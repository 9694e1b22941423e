#include "core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <unistd.h>

#include <cstdio>

namespace cylhon {
namespace {
bool g_quiet = false;
}

void InitLogging(bool quiet, bool verbose) {
  g_quiet = quiet;
  auto logger = spdlog::stderr_color_st("cylhon");
  logger->set_pattern("[%H:%M:%S] %^%l%$ %v");
  logger->set_level(quiet     ? spdlog::level::warn
                    : verbose ? spdlog::level::debug
                              : spdlog::level::info);
  spdlog::set_default_logger(logger);
}

bool LoggingIsQuiet() { return g_quiet; }

Progress::Progress(std::string label, int64_t total, double plain_interval_s)
    : label_(std::move(label)),
      total_(total),
      plain_interval_s_(plain_interval_s),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Tick(int64_t count) {
  done_ += count;
  const auto now = std::chrono::steady_clock::now();
  const double since_print = std::chrono::duration<double>(now - last_print_).count();
  if ((terminal_ && since_print > 0.2) || (!terminal_ && since_print > plain_interval_s_)) {
    last_print_ = now;
    Print(false);
  }
}

void Progress::Finish() {
  if (finished_) return;
  finished_ = true;
  Print(true);
}

std::string Progress::Line() const {
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed_s > 0 ? done_ / elapsed_s : 0.0;
  char buffer[256];
  if (total_ > 0) {
    const double eta_s = rate > 0 ? (total_ - done_) / rate : 0.0;
    std::snprintf(buffer, sizeof(buffer), "%s: %lld/%lld (%.0f%%) %.1f/s ETA %.0fs elapsed %.0fs",
                  label_.c_str(), static_cast<long long>(done_), static_cast<long long>(total_),
                  100.0 * done_ / total_, rate, eta_s, elapsed_s);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%s: %lld %.1f/s elapsed %.0fs", label_.c_str(),
                  static_cast<long long>(done_), rate, elapsed_s);
  }
  return buffer;
}

void Progress::Print(bool final_line) {
  if (g_quiet) return;
  if (terminal_) {
    std::fprintf(stderr, "\r%s\033[K%s", Line().c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", Line().c_str());
  }
  std::fflush(stderr);
}

}  // namespace cylhon
