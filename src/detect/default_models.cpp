#include "detect/default_models.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

bool IsFolder(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error);
}

}  // namespace

DefaultModelKind DefaultModelFor(int kinect_count) {
  return kinect_count <= 1 ? DefaultModelKind::kSingleView : DefaultModelKind::kCompleteCloud;
}

std::string DefaultModelKindName(DefaultModelKind kind) {
  return kind == DefaultModelKind::kSingleView ? "single-view" : "complete-cloud";
}

std::string DefaultModelFileName(DefaultModelKind kind) {
  return kind == DefaultModelKind::kSingleView ? "spc.svm.xz" : "cpc.svm.xz";
}

std::string DefaultModelsDir() {
  const char* from_environment = std::getenv("CYLHON_MODELS_DIR");
  if (from_environment != nullptr && *from_environment != '\0') return from_environment;
  const fs::path in_source = fs::path(CYLHON_SOURCE_DIR) / "models";
  if (IsFolder(in_source)) return in_source.string();
  std::error_code error;
  const fs::path executable = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path beside = executable.parent_path().parent_path() / "models";
    if (IsFolder(beside)) return beside.string();
  }
  return in_source.string();
}

std::string FindDefaultModel(int kinect_count) {
  const DefaultModelKind kind = DefaultModelFor(kinect_count);
  const fs::path compressed = fs::path(DefaultModelsDir()) / DefaultModelFileName(kind);
  fs::path plain = compressed;
  plain.replace_extension();  // spc.svm.xz -> spc.svm
  std::error_code error;
  if (fs::is_regular_file(compressed, error)) return compressed.string();
  if (fs::is_regular_file(plain, error)) return plain.string();
  throw Error(compressed.string() + ": no shipped " + DefaultModelKindName(kind) +
              " model (the default for a recording of " + std::to_string(kinect_count) +
              (kinect_count == 1 ? " Kinect" : " Kinects") +
              "): run `make reproduce` to train it, set CYLHON_MODELS_DIR, or give --model");
}

}  // namespace cylhon
