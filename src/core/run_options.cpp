#include "core/run_options.h"

#include <cstdlib>

namespace cylhon {

const OptionsBinding<RunOptions>& RunOptionsBinding() {
  static const auto* binding = [] {
    auto* b = new OptionsBinding<RunOptions>("run", "Run-wide settings (--seed and --threads set these)");
    b->Int("seed", &RunOptions::seed, 0, 2147483647, "seed of every random draw, mixed with each sample's id")
        .Int("threads", &RunOptions::threads, 1, 256, "worker threads (outputs do not depend on it)");
    return b;
  }();
  return *binding;
}

Shard Shard::Parse(const std::string& text) {
  const auto slash = text.find('/');
  const std::string accepted = "--shard " + text + ": expected K/N with 1 <= K <= N";
  if (slash == std::string::npos) throw UsageError(accepted);
  char* end = nullptr;
  const long index = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + slash) throw UsageError(accepted);
  const long count = std::strtol(text.c_str() + slash + 1, &end, 10);
  if (*end != '\0' || slash + 1 == text.size()) throw UsageError(accepted);
  if (index < 1 || count < 1 || index > count || count > 100000) throw UsageError(accepted);
  return Shard{static_cast<int>(index), static_cast<int>(count)};
}

}  // namespace cylhon
