// Logging (spdlog, to stderr) and progress for long loops.
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <string>

namespace cylhon {

/// \brief Sets up the stderr logger; quiet shows warnings and errors only, verbose adds debug lines
/// (per-frame and per-cluster decisions). quiet wins over verbose.
void InitLogging(bool quiet, bool verbose = false);
bool LoggingIsQuiet();

/// \brief Count, rate and ETA of a long loop on stderr: a live line on a terminal, a plain line every
/// `plain_interval_s` seconds (and at the end) otherwise. Silent when logging is quiet.
class Progress {
 public:
  Progress(std::string label, int64_t total, double plain_interval_s = 10.0);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// \brief Records `count` more items done.
  void Tick(int64_t count = 1);
  /// \brief Prints the closing line (also done by the destructor).
  void Finish();
  /// \brief "label: done/total (pct%) rate/s ETA".
  std::string Line() const;

 private:
  void Print(bool final_line);
  std::string label_;
  int64_t total_;
  int64_t done_ = 0;
  double plain_interval_s_;
  bool terminal_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace cylhon
