// Options every run shares: the [run] section (--seed and --threads are shorthands for its keys) and
// the --shard K/N split of a batch stage's work.
#pragma once

#include <cstddef>
#include <string>

#include "core/config.h"

namespace cylhon {

/// \brief [run]: what every stage may read.
struct RunOptions {
  int seed = 1;     // seeds every random draw (with the sample's id)
  int threads = 1;  // worker threads for stages that parallelise (results do not depend on it)
};
const OptionsBinding<RunOptions>& RunOptionsBinding();

/// \brief Shard K of N (1 ≤ K ≤ N): item i belongs to shard ((i mod N) + 1).
struct Shard {
  int index = 1;
  int count = 1;
  bool Owns(size_t item) const { return static_cast<int>(item % count) == index - 1; }
  bool IsWhole() const { return count == 1; }
  std::string ToString() const { return std::to_string(index) + "/" + std::to_string(count); }
  /// \brief Parses "K/N"; throws cylhon::UsageError naming the text otherwise.
  static Shard Parse(const std::string& text);
};

}  // namespace cylhon
