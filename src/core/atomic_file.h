// Outputs are written to a temporary name beside the final one and renamed when complete, so a
// failed or killed run never leaves a partial file under the final name. Every write is checked: a
// full disk (or any other I/O error) becomes a cylhon::Error naming the final path and the cause,
// e.g. "out/a.h5: cannot write: no space left on device".
#pragma once

#include <string>
#include <string_view>

namespace cylhon {

/// \brief A temporary path for `final_path`; Commit() renames it into place, the destructor removes
/// it when Commit() was not reached (an exception unwound past it). While it lives, the temporary
/// file is known to the termination handler (core/termination.h), which removes it on SIGTERM.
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
  int slot_ = -1;  // the termination handler's record of temp_path_
  bool committed_ = false;
};

/// \brief Creates the parent folders of `path` (throws cylhon::Error naming it on failure).
void EnsureParentDirectory(const std::string& path);
/// \brief Writes `bytes` to `path` atomically: a checked write(2) loop, fsync (a node that dies
/// after the rename must not leave an empty file under the final name), then rename.
void WriteBytesAtomically(const std::string& path, std::string_view bytes);
/// \brief Writes `text` to `path` atomically (WriteBytesAtomically).
void WriteTextFileAtomically(const std::string& path, const std::string& text);
/// \brief Reads a whole file; throws cylhon::Error naming it when it cannot be read.
std::string ReadTextFile(const std::string& path);

/// \brief The cause of a failed write to `path` for an error message: "no space left on device"
/// when `error_number` is ENOSPC or the file system of `path` has no free block left (libraries
/// that do not keep errno, such as HDF5 and libsvm, still get the right cause), else strerror's
/// text.
std::string WriteFailureCause(const std::string& path, int error_number);
/// \brief The cylhon::Error for a failed write of `final_path`: "<final_path>: cannot write:
/// <cause>".
[[noreturn]] void ThrowWriteFailure(const std::string& final_path, const std::string& written_path,
                                    int error_number);

}  // namespace cylhon
