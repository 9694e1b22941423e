#include "core/integrity.h"

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rng.h"

namespace cylhon {
namespace {

constexpr std::string_view kMarker = "cylhon-integrity:size=";
constexpr std::string_view kChecksumField = ";checksum=";
constexpr size_t kHexDigits = 16;
constexpr uint64_t kSalt = 0x1A7E6C17ULL;  // checksums differ from other StableHash uses

std::string Hex(uint64_t value) {
  char text[kHexDigits + 1];
  std::snprintf(text, sizeof(text), "%016" PRIx64, value);
  return text;
}

bool ParseHex(std::string_view text, uint64_t* value) {
  if (text.size() != kHexDigits) return false;
  *value = 0;
  for (char c : text) {
    int digit = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    if (digit < 0) return false;
    *value = *value << 4 | static_cast<uint64_t>(digit);
  }
  return true;
}

// Offsets of the size and checksum digits of the one record in `bytes` (npos when none or several).
size_t FindRecord(std::string_view bytes) {
  const size_t at = bytes.find(kMarker);
  if (at == std::string_view::npos) return at;
  if (bytes.find(kMarker, at + 1) != std::string_view::npos) return std::string_view::npos;
  if (at + kMarker.size() + 2 * kHexDigits + kChecksumField.size() > bytes.size()) {
    return std::string_view::npos;
  }
  return at + kMarker.size();
}

uint64_t ChecksumWithZeros(std::string_view bytes, size_t digits_at) {
  std::string copy(bytes);
  const std::string zeros(kHexDigits, '0');
  copy.replace(digits_at, kHexDigits, zeros);
  copy.replace(digits_at + kHexDigits + kChecksumField.size(), kHexDigits, zeros);
  return StableHash(copy, kSalt);
}

std::string ReadAll(const std::string& path, bool* ok) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  *ok = static_cast<bool>(file) || file.eof();
  return bytes.str();
}

}  // namespace

std::string IntegrityPlaceholder() {
  return std::string(kMarker) + std::string(kHexDigits, '0') + std::string(kChecksumField) +
         std::string(kHexDigits, '0');
}

void SealIntegrity(std::string* bytes) {
  const size_t digits_at = FindRecord(*bytes);
  CYLHON_CHECK(digits_at != std::string::npos);
  const uint64_t checksum = ChecksumWithZeros(*bytes, digits_at);
  bytes->replace(digits_at, kHexDigits, Hex(bytes->size()));
  bytes->replace(digits_at + kHexDigits + kChecksumField.size(), kHexDigits, Hex(checksum));
}

std::string CheckIntegrity(std::string_view bytes) {
  const size_t digits_at = FindRecord(bytes);
  if (digits_at == std::string_view::npos)
    return "no integrity record (truncated, damaged or not sealed)";
  uint64_t size = 0, checksum = 0;
  const size_t checksum_at = digits_at + kHexDigits + kChecksumField.size();
  if (!ParseHex(bytes.substr(digits_at, kHexDigits), &size) ||
      bytes.substr(digits_at + kHexDigits, kChecksumField.size()) != kChecksumField ||
      !ParseHex(bytes.substr(checksum_at, kHexDigits), &checksum)) {
    return "integrity record unreadable (damaged)";
  }
  if (size != bytes.size()) {
    return "size " + std::to_string(bytes.size()) + " bytes, expected " + std::to_string(size) +
           (bytes.size() < size ? " (truncated)" : " (damaged)");
  }
  if (ChecksumWithZeros(bytes, digits_at) != checksum) return "checksum mismatch (damaged)";
  return "";
}

std::string CheckFileIntegrity(const std::string& path) {
  bool ok = false;
  const std::string bytes = ReadAll(path, &ok);
  if (!ok) return "cannot read";
  return CheckIntegrity(bytes);
}

std::string SidecarPath(const std::string& path) { return path + ".sum"; }

void WriteSidecar(const std::string& path, std::string_view bytes, const SidecarRecord& record) {
  WriteTextFileAtomically(SidecarPath(path), "size " + std::to_string(bytes.size()) +
                                                 "\nchecksum " + Hex(StableHash(bytes, kSalt)) +
                                                 "\nkey " + Hex(StableHash(record.key)) +
                                                 "\ncommit " + record.commit + "\n");
}

std::string CheckSidecar(const std::string& path, const std::string& key, std::string* commit) {
  bool ok = false;
  const std::string record_text = ReadAll(SidecarPath(path), &ok);
  if (!ok || record_text.empty()) return "no integrity record " + SidecarPath(path);
  std::istringstream record(record_text);
  std::string size_word, checksum_word, key_word, commit_word, checksum, stored_key;
  uint64_t size = 0;
  if (!(record >> size_word >> size >> checksum_word >> checksum >> key_word >> stored_key >>
        commit_word >> *commit) ||
      size_word != "size" || checksum_word != "checksum" || key_word != "key" ||
      commit_word != "commit") {
    return SidecarPath(path) + " unreadable (damaged)";
  }
  const std::string bytes = ReadAll(path, &ok);
  if (!ok) return "cannot read";
  if (bytes.size() != size) {
    return "size " + std::to_string(bytes.size()) + " bytes, expected " + std::to_string(size) +
           (bytes.size() < size ? " (truncated)" : " (damaged)");
  }
  if (Hex(StableHash(bytes, kSalt)) != checksum) return "checksum mismatch (damaged)";
  if (Hex(StableHash(key)) != stored_key) return "made with other options (key mismatch)";
  return "";
}

}  // namespace cylhon
