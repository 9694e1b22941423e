// Checks on the experiment caches (<work_dir>/descriptors, <work_dir>/models) before an entry is
// used. The caches are shared by many jobs of a cluster: an entry may be cut short by a lost node,
// bit-flipped, copied in from other options, or written by another code version. Each of these is
// named in a warning and the entry recomputed; it is never used. Entries are written whole under a
// temporary name and renamed (core/atomic_file.h), so racing jobs that fill the same entry each
// write the same bytes and no reader sees a half-written file.
#pragma once

#include <functional>
#include <string>

namespace cylhon {

/// \brief True when the descriptor store at `path` is whole (integrity record), was made for `key`
/// (its `cache_key` attribute) by this code version. Otherwise warns why and returns false.
bool UsableCachedStore(const std::string& path, const std::string& key);
/// \brief The `cache_key` attribute value a store made for `key` carries.
std::string CacheKeyAttribute(const std::string& key);

/// \brief True when the plain file at `path` (a libsvm model, a grid-search result) matches the
/// record beside it ("<path>.sum": size, checksum, `key`, code version). Otherwise warns why and
/// returns false.
bool UsableCachedFile(const std::string& path, const std::string& key);
/// \brief Where to write a plain entry before CommitCachedFile: "<path>.tmp.<pid>.<ending of path>"
/// (libsvm and matplotlib-style writers keep working on the name).
std::string CachedFileTempPath(const std::string& path);
/// \brief Puts the finished entry at `temp_path` in place: first its record "<path>.sum", then the
/// rename. A reader that sees the entry sees its record; racing writers write the same bytes to
/// both.
void CommitCachedFile(const std::string& temp_path, const std::string& path,
                      const std::string& key);

/// \brief A plain entry being written at CachedFileTempPath(path): Write() fills it, Commit() is
/// CommitCachedFile. The destructor removes the temporary file when Commit() was not reached (the
/// record could not be written on a full disk, ...), and while it lives the SIGTERM handler does.
class CachedFileOutput {
 public:
  CachedFileOutput(std::string path, std::string key);
  ~CachedFileOutput();
  CachedFileOutput(const CachedFileOutput&) = delete;
  CachedFileOutput& operator=(const CachedFileOutput&) = delete;

  /// \brief Runs `write(temp_path)`; a cylhon::Error it throws naming the temporary file is
  /// rethrown naming the entry's path, the name a user knows it by.
  void Write(const std::function<void(const std::string& temp_path)>& write);
  void Commit();

 private:
  std::string path_, key_, temp_path_;
  int slot_ = -1;  // the termination handler's record of temp_path_
  bool committed_ = false;
};

}  // namespace cylhon
