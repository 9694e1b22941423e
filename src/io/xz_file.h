// Reading .xz files (the shipped detectors in models/ are compressed to stay small in git). liblzma
// stays inside xz_file.cpp.
#pragma once

#include <string>

namespace cylhon {

/// \brief True when `path` ends in ".xz".
bool IsXzPath(const std::string& path);

/// \brief The decompressed bytes of the .xz file at `path`. Throws cylhon::Error naming `path` when
/// it cannot be read, is not xz data, is truncated or corrupt, or decompresses to more than
/// `max_bytes`.
std::string ReadXzFile(const std::string& path, size_t max_bytes = size_t{1} << 30);

}  // namespace cylhon
