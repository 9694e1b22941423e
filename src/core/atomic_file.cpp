#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.h"
#include "core/termination.h"

namespace cylhon {

AtomicOutput::AtomicOutput(std::string final_path)
    : final_path_(std::move(final_path)),
      temp_path_(final_path_ + ".tmp." + std::to_string(getpid())) {
  EnsureParentDirectory(final_path_);
  std::remove(temp_path_.c_str());
  slot_ = TrackTemporary(temp_path_);
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) std::remove(temp_path_.c_str());
  UntrackTemporary(slot_);
}

void AtomicOutput::Commit() {
  std::error_code error;
  std::filesystem::rename(temp_path_, final_path_, error);
  if (error) throw Error(final_path_ + ": cannot move the finished output into place: " + error.message());
  committed_ = true;
  NoteFinished(final_path_);
}

void EnsureParentDirectory(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code error;
  std::filesystem::create_directories(parent, error);
  if (error) {
    throw Error(parent.string() +
                ": cannot create folder: " + WriteFailureCause(parent.string(), error.value()));
  }
}

std::string WriteFailureCause(const std::string& path, int error_number) {
  bool full = error_number == ENOSPC;
  if (!full) {
    // The folder is what statvfs can always see (the file may be gone already).
    std::filesystem::path folder = std::filesystem::path(path).parent_path();
    if (folder.empty()) folder = ".";
    struct statvfs status {};
    full = statvfs(folder.c_str(), &status) == 0 && status.f_bavail == 0 && status.f_blocks > 0;
  }
  if (full) return "no space left on device";
  if (error_number == 0) return "I/O error";
  std::string text = std::strerror(error_number);
  if (!text.empty()) text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  return text;
}

void ThrowWriteFailure(const std::string& final_path, const std::string& written_path,
                       int error_number) {
  throw Error(final_path + ": cannot write: " + WriteFailureCause(written_path, error_number));
}

void WriteBytesAtomically(const std::string& path, std::string_view bytes) {
  AtomicOutput output(path);
  const int fd = ::open(output.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) ThrowWriteFailure(path, output.temp_path(), errno);
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t count = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (count < 0 && errno == EINTR) continue;
    if (count <= 0) {
      const int error_number = count < 0 ? errno : ENOSPC;  // write(2) of 0 bytes: the disk is full
      ::close(fd);
      ThrowWriteFailure(path, output.temp_path(), error_number);
    }
    written += static_cast<size_t>(count);
  }
  if (::fsync(fd) != 0 &&
      errno != EINVAL) {  // EINVAL: a file system without fsync (e.g. some FUSE)
    const int error_number = errno;
    ::close(fd);
    ThrowWriteFailure(path, output.temp_path(), error_number);
  }
  if (::close(fd) != 0) ThrowWriteFailure(path, output.temp_path(), errno);
  output.Commit();
}

void WriteTextFileAtomically(const std::string& path, const std::string& text) {
  WriteBytesAtomically(path, text);
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": cannot open");
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

}  // namespace cylhon
