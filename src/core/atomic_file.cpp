#include "core/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.h"

namespace cylhon {

AtomicOutput::AtomicOutput(std::string final_path)
    : final_path_(std::move(final_path)),
      temp_path_(final_path_ + ".tmp." + std::to_string(getpid())) {
  EnsureParentDirectory(final_path_);
  std::remove(temp_path_.c_str());
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) std::remove(temp_path_.c_str());
}

void AtomicOutput::Commit() {
  std::error_code error;
  std::filesystem::rename(temp_path_, final_path_, error);
  if (error) throw Error(final_path_ + ": cannot move the finished output into place: " + error.message());
  committed_ = true;
}

void EnsureParentDirectory(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code error;
  std::filesystem::create_directories(parent, error);
  if (error) throw Error(parent.string() + ": cannot create folder: " + error.message());
}

void WriteTextFileAtomically(const std::string& path, const std::string& text) {
  AtomicOutput output(path);
  {
    std::ofstream file(output.temp_path(), std::ios::binary);
    file << text;
    file.flush();
    if (!file) throw Error(path + ": cannot write");
  }
  output.Commit();
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": cannot open");
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

}  // namespace cylhon
