#include "experiments/cache_entry.h"

#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/integrity.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/termination.h"
#include "core/version.h"
#include "io/stores.h"

namespace cylhon {

std::string CacheKeyAttribute(const std::string& key) {
  char text[17];
  std::snprintf(text, sizeof(text), "%016" PRIx64, StableHash(key, 0xCAC4EULL));
  return text;
}

bool UsableCachedStore(const std::string& path, const std::string& key) {
  if (!std::filesystem::exists(path)) return false;
  const std::string problem = StoreIntegrityProblem(path, /*absent_ok=*/false);
  if (!problem.empty()) {
    spdlog::warn("{}: cache entry damaged ({}): recomputed", path, problem);
    return false;
  }
  try {
    const StoreAttributes attributes = ReadStoreAttributes(path);
    const auto commit = attributes.find("git_commit");
    const std::string stored_commit = commit == attributes.end() ? "unknown" : commit->second;
    if (stored_commit != GitCommit()) {
      spdlog::warn("{}: cache entry written by cylhon commit {}, this is commit {}: recomputed",
                   path, stored_commit, GitCommit());
      return false;
    }
    const auto stored_key = attributes.find("cache_key");
    if (stored_key == attributes.end() || stored_key->second != CacheKeyAttribute(key)) {
      spdlog::warn("{}: cache entry made with other options or inputs: recomputed", path);
      return false;
    }
  } catch (const Error& error) {
    spdlog::warn("{}: cache entry unreadable ({}): recomputed", path, error.what());
    return false;
  }
  return true;
}

bool UsableCachedFile(const std::string& path, const std::string& key) {
  if (!std::filesystem::exists(path)) return false;
  std::string commit;
  const std::string problem = CheckSidecar(path, key, &commit);
  if (!problem.empty()) {
    spdlog::warn("{}: cache entry damaged or unverifiable ({}): recomputed", path, problem);
    return false;
  }
  if (commit != GitCommit()) {
    spdlog::warn("{}: cache entry written by cylhon commit {}, this is commit {}: recomputed", path,
                 commit, GitCommit());
    return false;
  }
  return true;
}

std::string CachedFileTempPath(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid()) +
         std::filesystem::path(path).extension().string();
}

void CommitCachedFile(const std::string& temp_path, const std::string& path,
                      const std::string& key) {
  std::ifstream file(temp_path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  if (!file && !file.eof()) throw Error(temp_path + ": cannot read back to record its checksum");
  WriteSidecar(path, bytes.str(), {key, GitCommit()});
  std::error_code error;
  std::filesystem::rename(temp_path, path, error);
  if (error)
    throw Error(path + ": cannot move the finished cache entry into place: " + error.message());
}

CachedFileOutput::CachedFileOutput(std::string path, std::string key)
    : path_(std::move(path)), key_(std::move(key)), temp_path_(CachedFileTempPath(path_)) {
  slot_ = TrackTemporary(temp_path_);
}

CachedFileOutput::~CachedFileOutput() {
  if (!committed_) std::remove(temp_path_.c_str());
  UntrackTemporary(slot_);
}

void CachedFileOutput::Write(const std::function<void(const std::string& temp_path)>& write) {
  try {
    write(temp_path_);
  } catch (const Error& error) {
    const std::string message = error.what();
    if (message.rfind(temp_path_, 0) != 0) throw;
    throw Error(path_ + message.substr(temp_path_.size()));
  }
}

void CachedFileOutput::Commit() {
  CommitCachedFile(temp_path_, path_, key_);
  committed_ = true;
}

}  // namespace cylhon
