#include "core/rng.h"

#include <fstream>
#include <vector>

#include "core/error.h"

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

uint64_t StableFileHash(const std::string& path, uint64_t salt) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": cannot open");
  uint64_t hash = salt;
  std::vector<char> buffer(1 << 20);
  while (file.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || file.gcount() > 0)
    hash = StableHash(std::string_view(buffer.data(), static_cast<size_t>(file.gcount())), hash);
  if (file.bad()) throw Error(path + ": read error");
  return hash;
}

}  // namespace cylhon
