#include "core/rng.h"

namespace cylhon {

uint64_t StableHash(std::string_view text, uint64_t salt) {
  uint64_t hash = 1469598103934665603ULL ^ salt;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  // splitmix64 finaliser: spreads nearby inputs over the whole range.
  hash += 0x9E3779B97F4A7C15ULL;
  hash = (hash ^ (hash >> 30)) * 0xBF58476D1CE4E5B9ULL;
  hash = (hash ^ (hash >> 27)) * 0x94D049BB133111EBULL;
  return hash ^ (hash >> 31);
}

}  // namespace cylhon
