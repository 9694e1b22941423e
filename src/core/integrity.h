// Integrity records: a file's size and checksum kept inside it (HDF5 stores) or beside it (libsvm
// models and other plain files, whose formats have no room for one), so that a cache entry cut
// short by a lost node, bit-flipped on a disk, or copied in from other options is detected before
// use.
//
// Inside a file: the writer puts Placeholder() in a string attribute ("integrity"), takes the
// file's bytes, and Seal() overwrites the placeholder's zeros with the file size and the 64-bit
// checksum of the bytes as they were with the zeros. Check() undoes that and compares. The
// attribute stays a plain string for h5py: "cylhon-integrity:size=<hex>;checksum=<hex>".
#pragma once

#include <string>
#include <string_view>

namespace cylhon {

/// \brief The attribute value to write before sealing (fixed length, zeros for the numbers).
std::string IntegrityPlaceholder();
/// \brief Fills the one placeholder in `bytes` with their size and checksum (CHECK-fails without
/// one).
void SealIntegrity(std::string* bytes);
/// \brief "" when `bytes` hold a sealed record that matches them; else what is wrong ("no integrity
/// record", "size 1200 bytes, expected 4096 (truncated)", "checksum mismatch (damaged)").
std::string CheckIntegrity(std::string_view bytes);
/// \brief CheckIntegrity on a whole file ("cannot read" when it cannot be read).
std::string CheckFileIntegrity(const std::string& path);

/// \brief A record beside a plain file: "<path>.sum" holding its size, checksum, the key of what it
/// was computed from (e.g. options) and the code version that wrote it.
struct SidecarRecord {
  std::string key;     // what the entry was computed from (compared by the reader)
  std::string commit;  // code version (GitCommit()) that wrote it
};
std::string SidecarPath(const std::string& path);
/// \brief Writes "<path>.sum" atomically for a file at `path` holding `bytes`.
void WriteSidecar(const std::string& path, std::string_view bytes, const SidecarRecord& record);
/// \brief "" when "<path>.sum" exists, matches the file's size and checksum and holds `key`; else
/// what is wrong. `commit` receives the stored code version (when the record could be read).
std::string CheckSidecar(const std::string& path, const std::string& key, std::string* commit);

}  // namespace cylhon
