// Fuzz targets whose reader takes a path: the input is written to one temporary file per process.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace cylhon::fuzz {

/// \brief Writes data to "<tmp>/cylhon_fuzz_<tag>_<pid><suffix>" and returns the path.
inline std::string WriteTempFile(const char* tag, const char* suffix, const uint8_t* data,
                                 size_t size) {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("cylhon_fuzz_" + std::string(tag) + "_" +
                                    std::to_string(getpid()) + suffix))
                                      .string();
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return path;
  if (size > 0) std::fwrite(data, 1, size, file);
  std::fclose(file);
  return path;
}

}  // namespace cylhon::fuzz
