// A fresh temporary folder per test, removed afterwards.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <memory>
#include <string>

namespace cylhon::testing {

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("cylhon_test_" + name + "_" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// \brief A folder for the whole test program, "<tmp>/cylhon_<name>_<pid>", removed when it exits.
inline std::string ProgramTempDir(const std::string& name) {
  static const struct Cleanup {
    std::filesystem::path path;
    ~Cleanup() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } cleanup{std::filesystem::temp_directory_path() /
            ("cylhon_" + name + "_" + std::to_string(getpid()))};
  std::filesystem::create_directories(cleanup.path);
  return cleanup.path.string();
}

/// \brief The whole content of a file ("" when it cannot be read).
inline std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

/// \brief Runs a shell command, returns its exit status and fills `output` with stdout+stderr.
inline int RunCommand(const std::string& command, std::string* output) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((command + " 2>&1").c_str(), "r"), pclose);
  if (!pipe) return -1;
  char buffer[4096];
  output->clear();
  size_t read = 0;
  while ((read = fread(buffer, 1, sizeof(buffer), pipe.get())) > 0) output->append(buffer, read);
  const int status = pclose(pipe.release());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace cylhon::testing
