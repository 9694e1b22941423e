// Seeded randomness: every draw is seeded from the run's seed and the sample's id, so any sample can
// be regenerated alone and a shard produces the same bytes as a full run.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <string_view>

namespace cylhon {

/// \brief A stable 64-bit hash (FNV-1a then a splitmix64 finaliser); identical on every platform.
uint64_t StableHash(std::string_view text, uint64_t salt = 0);

/// \brief StableHash over a file's bytes, read in 1 MiB chunks (each chunk's hash salts the next);
/// throws cylhon::Error naming the file when it cannot be read.
uint64_t StableFileHash(const std::string& path, uint64_t salt = 0);

/// \brief The seed for one sample: mixes the run's seed with the sample's id (e.g. "s003/0012").
inline uint64_t SeedFor(uint64_t run_seed, std::string_view sample_id) {
  return StableHash(sample_id, run_seed);
}

/// \brief The generator used everywhere in cylhon.
using Rng = std::mt19937_64;

}  // namespace cylhon
