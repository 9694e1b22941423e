// The Sweet Home 3D catalogue manifest (DESIGN §4.1): Java .properties files of the unpacked cache
// parsed into AssetEntry records. Mesh import is in asset_mesh.cpp.
#include "sim/assets.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

using Properties = std::map<std::string, std::string>;

/// Appends one code point as UTF-8.
void AppendUtf8(unsigned code, std::string* out) {
  if (code < 0x80) {
    out->push_back(static_cast<char>(code));
  } else if (code < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (code >> 6)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xE0 | (code >> 12)));
    out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
  }
}

/// Decodes a Java .properties value or key: ISO-8859-1 bytes, backslash escapes (\uXXXX, \t, \n,
/// ...).
std::string DecodeProperty(const std::string& raw) {
  std::string out;
  for (size_t i = 0; i < raw.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(raw[i]);
    if (c == '\\' && i + 1 < raw.size()) {
      const char next = raw[++i];
      if (next == 'u' && i + 4 < raw.size()) {
        const std::string hex = raw.substr(i + 1, 4);
        const auto is_hex = [](char h) {
          return std::isxdigit(static_cast<unsigned char>(h)) != 0;
        };
        if (std::all_of(hex.begin(), hex.end(), is_hex)) {
          AppendUtf8(static_cast<unsigned>(std::stoul(hex, nullptr, 16)), &out);
          i += 4;
          continue;
        }
      }
      switch (next) {
        case 't':
          out.push_back('\t');
          break;
        case 'n':
          out.push_back('\n');
          break;
        case 'r':
          out.push_back('\r');
          break;
        case 'f':
          out.push_back('\f');
          break;
        default:
          AppendUtf8(static_cast<unsigned char>(next), &out);
          break;
      }
    } else {
      AppendUtf8(c, &out);  // ISO-8859-1 byte = code point
    }
  }
  return out;
}

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t\f\r\n");
  if (begin == std::string::npos) return "";
  const size_t end = text.find_last_not_of(" \t\f\r\n");
  return text.substr(begin, end - begin + 1);
}

/// Reads a Java .properties file (comments '#'/'!', key=value or key:value, '\' line
/// continuations).
Properties ReadProperties(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot read the catalogue properties file");
  Properties properties;
  std::string line, logical;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = Trim(line);
    if (logical.empty() && (trimmed.empty() || trimmed[0] == '#' || trimmed[0] == '!')) continue;
    // An odd number of trailing backslashes continues the line.
    size_t slashes = 0;
    while (slashes < trimmed.size() && trimmed[trimmed.size() - 1 - slashes] == '\\') ++slashes;
    if (slashes % 2 == 1) {
      logical += trimmed.substr(0, trimmed.size() - 1);
      continue;
    }
    logical += trimmed;
    size_t split = std::string::npos;
    for (size_t i = 0; i < logical.size(); ++i) {
      if (logical[i] == '\\') {
        ++i;
        continue;
      }
      if (logical[i] == '=' || logical[i] == ':') {
        split = i;
        break;
      }
    }
    if (split != std::string::npos) {
      properties[DecodeProperty(Trim(logical.substr(0, split)))] =
          DecodeProperty(Trim(logical.substr(split + 1)));
    }
    logical.clear();
  }
  return properties;
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

/// Keeps [A-Za-z0-9_.-], replaces anything else by '_' (ids have no spaces or commas).
std::string SanitizeId(const std::string& text) {
  std::string out;
  for (const unsigned char c : text) {
    out.push_back(std::isalnum(c) || c == '_' || c == '.' || c == '-' ? static_cast<char>(c) : '_');
  }
  return out;
}

double ParseCm(const Properties& properties, const std::string& key, const fs::path& file,
               bool required) {
  const auto it = properties.find(key);
  if (it == properties.end() || it->second.empty()) {
    if (required) throw Error(file.string() + ": " + key + " missing (expected a size in cm)");
    return 0.0;
  }
  try {
    size_t used = 0;
    const double value = std::stod(it->second, &used);
    if (Trim(it->second.substr(used)).empty()) return value / 100.0;
  } catch (const std::exception&) {
  }
  throw Error(file.string() + ": " + key + " = '" + it->second + "' (expected a number of cm)");
}

Eigen::Matrix3d ParseRotation(const std::string& text, const fs::path& file,
                              const std::string& key) {
  std::istringstream in(text);
  Eigen::Matrix3d rotation;
  for (int i = 0; i < 9; ++i) {
    if (!(in >> rotation(i / 3, i % 3))) {
      throw Error(file.string() + ": " + key + " = '" + text +
                  "' (expected 9 numbers, row-major 3x3)");
    }
  }
  return rotation;
}

/// Pose of a person from the catalogue name ("Holding female", "Sitting boy", "Lying down male",
/// ...).
std::string PoseFromName(const std::string& name) {
  const std::string lower = Lower(name);
  if (lower.find("holding") != std::string::npos) return "holding";
  if (lower.find("sitting") != std::string::npos || lower.find("seated") != std::string::npos) {
    return "sitting";
  }
  if (lower.find("lying") != std::string::npos) return "lying";
  return "standing";
}

/// A person: the catalogue tags it "Human" (the Characters category also holds animals; the default
/// Mannequin is filed under Miscellaneous).
bool IsHuman(const std::string& tags) {
  std::istringstream in(tags);
  std::string tag;
  while (std::getline(in, tag, ',')) {
    if (Lower(Trim(tag)) == "human") return true;
  }
  return false;
}

/// Whether an OBJ file has at least one face ("f ..." line); false for a missing file.
bool ObjHasFaces(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const size_t start = line.find_first_not_of(" \t");
    if (start != std::string::npos && start + 1 < line.size() && line[start] == 'f' &&
        (line[start + 1] == ' ' || line[start + 1] == '\t')) {
      return true;
    }
  }
  return false;
}

/// Parses one archive's catalogue into entries (in catalogue index order).
void AppendLibrary(const fs::path& archive_dir, const fs::path& properties_file,
                   const std::string& library, std::vector<AssetEntry>* entries) {
  const Properties properties = ReadProperties(properties_file);
  std::string licence;
  if (const auto it = properties.find("license"); it != properties.end()) licence = it->second;
  // Catalogue indices N of the keys id#N, in numeric order.
  std::vector<int> indices;
  for (const auto& [key, value] : properties) {
    if (key.rfind("id#", 0) == 0) indices.push_back(std::atoi(key.c_str() + 3));
  }
  std::sort(indices.begin(), indices.end());
  for (const int index : indices) {
    const std::string n = "#" + std::to_string(index);
    auto value = [&](const std::string& key) {
      const auto it = properties.find(key + n);
      return it == properties.end() ? std::string() : it->second;
    };
    AssetEntry entry;
    entry.library = library;
    const std::string catalog_id = value("id");
    const size_t hash = catalog_id.find('#');
    std::string local = hash == std::string::npos ? catalog_id : catalog_id.substr(hash + 1);
    if (local.empty()) local = value("name");
    if (local.empty()) local = std::to_string(index);
    entry.id = SanitizeId(library) + "/" + SanitizeId(local);
    entry.name = value("name");
    entry.category = value("category");
    entry.asset_class = IsHuman(value("tags")) ? "human" : "object";
    if (entry.asset_class == "human") entry.pose = PoseFromName(entry.name);
    entry.width_m = ParseCm(properties, "width" + n, properties_file, true);
    entry.depth_m = ParseCm(properties, "depth" + n, properties_file, true);
    entry.height_m = ParseCm(properties, "height" + n, properties_file, true);
    entry.elevation_m = ParseCm(properties, "elevation" + n, properties_file, false);
    if (const std::string rotation = value("modelRotation"); !rotation.empty()) {
      entry.model_rotation = ParseRotation(rotation, properties_file, "modelRotation" + n);
    }
    std::string model = value("model");
    if (model.empty()) throw Error(properties_file.string() + ": model" + n + " missing");
    while (!model.empty() && model.front() == '/') model.erase(model.begin());  // zip-root relative
    entry.model_path = (archive_dir / model).lexically_normal().string();
    const std::string creator = value("creator");
    entry.licence = licence.empty() ? creator : licence;
    if (const std::string own = value("license"); !own.empty()) entry.licence = own;
    entry.reserved = entry.asset_class == "human" &&
                     (library == "KatorLegaz" || library == "Scopia" ||
                      (library == "default" && Lower(entry.name) == "mannequin"));
    // Light sources may be bare markers without surfaces: look for a face in their (small) OBJ.
    if (!value("lightSourceX").empty()) entry.renderable = ObjHasFaces(entry.model_path);
    entries->push_back(std::move(entry));
  }
}

}  // namespace

const AssetEntry& AssetCatalog::Get(const std::string& id) const {
  for (const AssetEntry& entry : entries) {
    if (entry.id == id) return entry;
  }
  throw Error("asset id '" + id + "': not in the catalogue (" + std::to_string(entries.size()) +
              " entries; ids look like 'Reallusion/female01')");
}

std::vector<const AssetEntry*> AssetCatalog::Select(const std::string& asset_class,
                                                    const std::string& pose,
                                                    bool include_reserved) const {
  std::vector<const AssetEntry*> selected;
  for (const AssetEntry& entry : entries) {
    if (entry.asset_class != asset_class) continue;
    if (!pose.empty() && entry.pose != pose) continue;
    if (entry.reserved && !include_reserved) continue;
    if (!entry.renderable) continue;
    selected.push_back(&entry);
  }
  return selected;
}

AssetCatalog LoadAssetCatalog(const std::string& cache_dir) {
  const fs::path cache(cache_dir);
  const fs::path archives = cache / "archives";
  if (!fs::is_regular_file(cache / ".fetch_assets.done") || !fs::is_directory(archives)) {
    throw Error(cache_dir + ": asset cache missing; run scripts/fetch_assets.sh " + cache_dir);
  }
  std::vector<std::string> plugins;
  for (const auto& item : fs::directory_iterator(archives)) {
    const std::string name = item.path().filename().string();
    if (item.is_directory() && name != "default" && name.find(".tmp") == std::string::npos) {
      plugins.push_back(name);
    }
  }
  std::sort(plugins.begin(), plugins.end());
  AssetCatalog catalog;
  const fs::path default_dir = archives / "default";
  const fs::path default_properties =
      default_dir / "com/eteks/sweethome3d/io/DefaultFurnitureCatalog.properties";
  if (!fs::is_regular_file(default_properties)) {
    throw Error(default_properties.string() +
                ": default catalogue missing; run scripts/fetch_assets.sh " + cache_dir);
  }
  AppendLibrary(default_dir, default_properties, "default", &catalog.entries);
  for (const std::string& plugin : plugins) {
    const fs::path file = archives / plugin / "PluginFurnitureCatalog.properties";
    if (!fs::is_regular_file(file)) continue;  // not a furniture library
    AppendLibrary(archives / plugin, file, plugin, &catalog.entries);
  }
  // Ids must be unique: suffix repeats with their occurrence number (stable: catalogue order).
  std::map<std::string, int> seen;
  for (AssetEntry& entry : catalog.entries) {
    const int count = seen[entry.id]++;
    if (count > 0) entry.id += "_" + std::to_string(count + 1);
  }
  return catalog;
}

std::string DefaultAssetCache() {
  if (const char* env = std::getenv("CYLHON_ASSET_CACHE"); env != nullptr && env[0] != '\0') {
    return env;
  }
#ifdef CYLHON_SOURCE_DIR
  const fs::path source_dir(CYLHON_SOURCE_DIR);
#else
  // This file is src/sim/assets.cpp of the source tree (the build passes absolute paths).
  const fs::path source_dir = fs::path(__FILE__).parent_path().parent_path().parent_path();
#endif
  return (source_dir / "cache" / "assets").string();
}

}  // namespace cylhon
