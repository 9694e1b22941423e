// Small text helpers shared by the stages: cache names from hashes, comma-list option values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cylhon {

/// \brief `value` as 16 lower-case hex digits (a StableHash in a file or folder name).
std::string Hex64(uint64_t value);
/// \brief `text` without leading and trailing spaces and tabs.
std::string TrimBlanks(const std::string& text);
/// \brief "a, b,,c " -> {"a", "b", "c"}: split at commas, each item trimmed, empty items dropped.
std::vector<std::string> SplitCommaList(const std::string& text);

}  // namespace cylhon
