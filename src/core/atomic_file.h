// Outputs are written to a temporary name beside the final one and renamed when complete, so a failed
// or killed run never leaves a partial file under the final name.
#pragma once

#include <string>

namespace cylhon {

/// \brief A temporary path for `final_path`; Commit() renames it into place, the destructor removes it
/// when Commit() was not reached (an exception unwound past it).
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string final_path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  /// \brief Where to write: "<final>.tmp.<pid>" in the same folder (same file system, so rename is atomic).
  const std::string& temp_path() const { return temp_path_; }
  const std::string& final_path() const { return final_path_; }
  /// \brief Renames the temporary file onto the final path; throws cylhon::Error when that fails.
  void Commit();

 private:
  std::string final_path_;
  std::string temp_path_;
  bool committed_ = false;
};

/// \brief Creates the parent folders of `path` (throws cylhon::Error naming it on failure).
void EnsureParentDirectory(const std::string& path);
/// \brief Writes `text` to `path` atomically.
void WriteTextFileAtomically(const std::string& path, const std::string& text);
/// \brief Reads a whole file; throws cylhon::Error naming it when it cannot be read.
std::string ReadTextFile(const std::string& path);

}  // namespace cylhon
