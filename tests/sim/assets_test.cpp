// Asset catalogue and OBJ import (DESIGN §4.1, "Assets"). Catalogue tests need the cache of
// scripts/fetch_assets.sh and skip with a message without it; the OBJ import tests use a tiny
// generated OBJ + MTL + texture.
#include "sim/assets.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "core/error.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("cylhon_assets_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

/// Bounding box of a mesh's vertices.
void Bounds(const Mesh& mesh, Eigen::Vector3f* low, Eigen::Vector3f* high) {
  *low = Eigen::Vector3f::Constant(1e30f);
  *high = -*low;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    *low = low->cwiseMin(v);
    *high = high->cwiseMax(v);
  }
}

std::string ExpectThrowMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected a cylhon::Error";
  return "";
}

// ---- tiny generated OBJ ----

// A box 2 × 4 × 6 model units (X × Y × Z, Y up) as quads, a tip vertex in front (+Z) of it, one
// triangle written twice with reversed winding, a material with a 2×1 texture (left red, right
// blue).
struct TinyObj {
  fs::path dir, obj;
};

TinyObj WriteTinyObj(const std::string& name, bool with_mtl) {
  TinyObj tiny;
  tiny.dir = TempDir(name);
  tiny.obj = tiny.dir / "box.obj";
  std::ostringstream obj;
  if (with_mtl) obj << "mtllib box.mtl\n";
  // 8 box corners: x in [10, 12], y in [-2, 2], z in [0, 6]; tip at (11, 0, 7) in front (+Z).
  for (int i = 0; i < 8; ++i) {
    obj << "v " << (i & 1 ? 12 : 10) << " " << (i & 2 ? 2 : -2) << " " << (i & 4 ? 6 : 0) << "\n";
  }
  obj << "v 11 0 7\n";
  obj << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  if (with_mtl) obj << "usemtl painted\n";
  // Quads (1-based): -z face, +z face, -x, +x, -y, +y.
  obj << "f 1/1 3/2 4/3 2/4\nf 5/1 6/2 8/3 7/4\nf 1/1 5/2 7/3 3/4\nf 2/1 4/2 8/3 6/4\n"
         "f 1/1 2/2 6/3 5/4\nf 3/1 7/2 8/3 4/4\n";
  obj << "usemtl unknown_material\n";
  obj << "f 6 8 9\nf 9 8 6\n";  // the same triangle twice, reversed winding
  WriteFile(tiny.obj, obj.str());
  if (with_mtl) {
    WriteFile(tiny.dir / "box.mtl", "newmtl painted\nKd 0.25 0.5 0.75\nmap_Kd tex/box.png\n");
    fs::create_directories(tiny.dir / "tex");
    cv::Mat bgr(1, 2, CV_8UC3);
    bgr.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 255);  // red (BGR)
    bgr.at<cv::Vec3b>(0, 1) = cv::Vec3b(255, 0, 0);  // blue
    cv::imwrite((tiny.dir / "tex" / "box.png").string(), bgr);
  }
  return tiny;
}

AssetEntry TinyEntry(const TinyObj& tiny) {
  AssetEntry entry;
  entry.id = "test/box";
  entry.library = "test";
  entry.asset_class = "object";
  entry.width_m = 0.5;    // catalogue X
  entry.height_m = 1.75;  // catalogue Y
  entry.depth_m = 0.3;    // catalogue Z (front-back)
  entry.elevation_m = 0.2;
  entry.model_path = tiny.obj.string();
  return entry;
}

TEST(AssetMesh, TinyObjIsScaledCentredAndFacesPlusX) {
  const TinyObj tiny = WriteTinyObj("scale", true);
  const Mesh mesh = LoadAssetMesh(TinyEntry(tiny));
  Eigen::Vector3f low, high;
  Bounds(mesh, &low, &high);
  // x = depth (front-back), y = width, z = height from the elevation.
  EXPECT_NEAR(high.x() - low.x(), 0.3f, 1e-5f);
  EXPECT_NEAR(high.y() - low.y(), 0.5f, 1e-5f);
  EXPECT_NEAR(low.z(), 0.2f, 1e-5f);
  EXPECT_NEAR(high.z(), 0.2f + 1.75f, 1e-5f);
  EXPECT_NEAR(low.x() + high.x(), 0.0f, 1e-5f);
  EXPECT_NEAR(low.y() + high.y(), 0.0f, 1e-5f);
  // The tip (model +Z, the front) is the vertex of largest x, alone at the front.
  int tips = 0;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    if (v.x() > high.x() - 1e-5f) {
      ++tips;
      EXPECT_NEAR(v.y(), 0.0f, 1e-5f);  // model x = 11 is the middle of [10, 12]
    }
  }
  EXPECT_EQ(tips, 1);
  // 6 quads -> 12 triangles, + 1 of the 2 twins.
  EXPECT_EQ(mesh.triangles.size(), 13u);
  EXPECT_EQ(mesh.triangle_material.size(), mesh.triangles.size());
  EXPECT_EQ(mesh.corner_uv.size(), 3 * mesh.triangles.size());
}

TEST(AssetMesh, MaterialsTexturesAndFlippedV) {
  const TinyObj tiny = WriteTinyObj("material", true);
  const Mesh mesh = LoadAssetMesh(TinyEntry(tiny));
  ASSERT_EQ(mesh.textures.size(), 1u);
  const Texture& texture = mesh.textures[0];
  ASSERT_EQ(texture.width, 2);
  ASSERT_EQ(texture.height, 1);
  EXPECT_EQ(texture.rgb[0], 255);  // left texel red, in RGB order
  EXPECT_EQ(texture.rgb[2], 0);
  EXPECT_EQ(texture.rgb[5], 255);  // right texel blue
  // The first triangle has material "painted" with the texture; the twins get the default material.
  const Material& painted = mesh.materials[mesh.triangle_material[0]];
  EXPECT_EQ(painted.texture, 0);
  EXPECT_NEAR(painted.diffuse_rgb.y(), 0.5f, 1e-6f);
  const Material& fallback = mesh.materials[mesh.triangle_material.back()];
  EXPECT_EQ(fallback.texture, -1);
  // OBJ vertex 1 (10, -2, 0), the asset frame's (min x, min y, min z) corner, has vt 1 = (0, 0) in
  // the first face: with v flipped its corner uv is (0, 1). Vertex 3 (10, 2, 0) -> (min x, min y,
  // max z) has vt 2 = (1, 0) -> (1, 1) (asset = (model Z, model X, model Y)).
  Eigen::Vector3f low, high;
  Bounds(mesh, &low, &high);
  int checked = 0;
  for (size_t t = 0; t < 2; ++t) {  // the two triangles of the first quad
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = mesh.vertices[mesh.triangles[t][k]];
      if ((v - low).norm() < 1e-5f) {
        EXPECT_EQ(mesh.corner_uv[3 * t + k], Eigen::Vector2f(0, 1));
        ++checked;
      }
      if ((v - Eigen::Vector3f(low.x(), low.y(), high.z())).norm() < 1e-5f) {
        EXPECT_EQ(mesh.corner_uv[3 * t + k], Eigen::Vector2f(1, 1));
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 2);
}

TEST(AssetMesh, ObjWithoutMtlGetsTheDefaultColour) {
  const TinyObj tiny = WriteTinyObj("nomtl", false);
  const Mesh mesh = LoadAssetMesh(TinyEntry(tiny));
  ASSERT_EQ(mesh.materials.size(), 1u);
  EXPECT_EQ(mesh.materials[0].texture, -1);
  EXPECT_TRUE(mesh.textures.empty());
  for (const int material : mesh.triangle_material) EXPECT_EQ(material, 0);
}

TEST(AssetMesh, ModelRotationIsAppliedBeforeScaling) {
  const TinyObj tiny = WriteTinyObj("rotation", true);
  AssetEntry entry = TinyEntry(tiny);
  // A model stored Z up with its front at -Y: this rotation (row-major) brings it to Y up, front
  // +Z... applied here to our Y-up model, it sends model +Z (the tip) to catalogue -Y (the bottom).
  // clang-format off
  entry.model_rotation << 1, 0, 0,
                          0, 0, -1,
                          0, 1, 0;
  // clang-format on
  const Mesh mesh = LoadAssetMesh(entry);
  Eigen::Vector3f low, high;
  Bounds(mesh, &low, &high);
  EXPECT_NEAR(high.x() - low.x(), 0.3f, 1e-5f);
  EXPECT_NEAR(high.z() - low.z(), 1.75f, 1e-5f);
  int bottom = 0;
  for (const Eigen::Vector3f& v : mesh.vertices) bottom += v.z() < low.z() + 1e-5f;
  EXPECT_EQ(bottom, 1);  // the tip alone is lowest
}

TEST(AssetMesh, MissingOrBadObjNamesTheFile) {
  AssetEntry entry;
  entry.id = "test/missing";
  entry.model_path = (TempDir("missing") / "nothing.obj").string();
  EXPECT_NE(ExpectThrowMessage([&] { LoadAssetMesh(entry); }).find("nothing.obj"),
            std::string::npos);
  const fs::path bad = TempDir("bad") / "bad.obj";
  WriteFile(bad, "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  entry.model_path = bad.string();
  EXPECT_NE(ExpectThrowMessage([&] { LoadAssetMesh(entry); }).find("bad.obj"), std::string::npos);
}

TEST(AssetCatalog, MissingCacheTellsToRunTheFetchScript) {
  const std::string cache = (TempDir("nocache") / "cache").string();
  const std::string message = ExpectThrowMessage([&] { LoadAssetCatalog(cache); });
  EXPECT_NE(message.find(cache), std::string::npos);
  EXPECT_NE(message.find("scripts/fetch_assets.sh"), std::string::npos);
}

TEST(AssetCatalog, DefaultCacheFollowsTheEnvironment) {
  const char* previous = std::getenv("CYLHON_ASSET_CACHE");
  const std::string saved = previous ? previous : "";
  ::setenv("CYLHON_ASSET_CACHE", "/some/where/assets", 1);
  EXPECT_EQ(DefaultAssetCache(), "/some/where/assets");
  ::unsetenv("CYLHON_ASSET_CACHE");
  EXPECT_EQ(DefaultAssetCache(), std::string(CYLHON_SOURCE_DIR) + "/cache/assets");
  if (previous) ::setenv("CYLHON_ASSET_CACHE", saved.c_str(), 1);
}

TEST(AssetCatalog, SelectAndGetOnAHandMadeCatalogue) {
  AssetCatalog catalog;
  for (const auto& [id, cls, pose, reserved] :
       std::vector<std::tuple<std::string, std::string, std::string, bool>>{
           {"a/1", "human", "standing", false},
           {"a/2", "human", "holding", false},
           {"b/3", "human", "standing", true},
           {"a/4", "object", "", false}}) {
    AssetEntry entry;
    entry.id = id;
    entry.asset_class = cls;
    entry.pose = pose;
    entry.reserved = reserved;
    catalog.entries.push_back(entry);
  }
  EXPECT_EQ(catalog.Select("human").size(), 2u);
  EXPECT_EQ(catalog.Select("human", "", true).size(), 3u);
  EXPECT_EQ(catalog.Select("human", "standing").size(), 1u);
  EXPECT_EQ(catalog.Select("object").size(), 1u);
  EXPECT_EQ(catalog.Get("a/4").asset_class, "object");
  EXPECT_NE(ExpectThrowMessage([&] { catalog.Get("nope/42"); }).find("nope/42"), std::string::npos);
}

// ---- the real catalogue (needs the cache) ----

class RealCatalog : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string cache = DefaultAssetCache();
    if (!fs::exists(fs::path(cache) / ".fetch_assets.done")) return;
    catalog_ = new AssetCatalog(LoadAssetCatalog(cache));
  }
  static void TearDownTestSuite() {
    delete catalog_;
    catalog_ = nullptr;
  }
  void SetUp() override {
    if (catalog_ == nullptr) {
      GTEST_SKIP() << "asset cache " << DefaultAssetCache()
                   << " missing; run scripts/fetch_assets.sh (or set CYLHON_ASSET_CACHE)";
    }
  }
  static AssetCatalog* catalog_;
};
AssetCatalog* RealCatalog::catalog_ = nullptr;

/// Splits one CSV line (double-quoted fields with "" escapes).
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

/// Rows of a CSV of data/sh3d (see its PROVENANCE.md) as column -> value maps (empty when the file
/// is absent).
std::vector<std::map<std::string, std::string>> ReadReferenceCsv(const std::string& name) {
  std::ifstream in(std::string(CYLHON_DATA_DIR) + "/sh3d/" + name);
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  if (!std::getline(in, line)) return rows;
  const std::vector<std::string> header = SplitCsv(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = SplitCsv(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

/// x range and mean x of the vertices whose height above the lowest vertex lies in [from, to] ×
/// height.
struct Band {
  float min_x = 1e30f, max_x = -1e30f, mean_x = 0;
};
Band BandOf(const Mesh& mesh, float low_z, float height, float from, float to) {
  Band band;
  double sum = 0;
  int count = 0;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    const float z = (v.z() - low_z) / height;
    if (z < from || z > to) continue;
    band.min_x = std::min(band.min_x, v.x());
    band.max_x = std::max(band.max_x, v.x());
    sum += v.x();
    ++count;
  }
  band.mean_x = count ? static_cast<float>(sum / count) : 0.0f;
  return band;
}

TEST_F(RealCatalog, PeopleMatchTheReferenceList) {
  const std::vector<const AssetEntry*> people = catalog_->Select("human", "", true);
  const auto reference = ReadReferenceCsv("people.csv");
  ASSERT_FALSE(reference.empty()) << CYLHON_DATA_DIR << "/sh3d/people.csv absent or empty";
  ASSERT_EQ(people.size(), reference.size());
  // Pose counts: people.csv poses start with standing / sitting / lying ("standing, holding" =
  // holding).
  std::map<std::string, int> expected_pose, pose;
  std::multiset<std::string> expected_people, found_people;
  for (const auto& row : reference) {
    const std::string& p = row.at("pose");
    const std::string base =
        p.find("holding") != std::string::npos ? "holding" : p.substr(0, p.find_first_of(" ,("));
    ++expected_pose[base];
    std::ostringstream key;
    key << row.at("source") << "|" << row.at("name") << "|" << base << "|"
        << std::lround(std::stod(row.at("height_cm")) * 10);
    expected_people.insert(key.str());
  }
  for (const AssetEntry* person : people) {
    ++pose[person->pose];
    std::ostringstream key;
    key << person->library << "|" << person->name << "|" << person->pose << "|"
        << std::lround(person->height_m * 1000);
    found_people.insert(key.str());
  }
  EXPECT_EQ(pose, expected_pose);
  EXPECT_EQ(found_people, expected_people);
  EXPECT_EQ(pose["standing"] + pose["holding"],
            17);  // DESIGN §4.1: 17 standing, 9 sitting, 4 lying
  EXPECT_EQ(pose["sitting"], 9);
  EXPECT_EQ(pose["lying"], 4);
}

TEST_F(RealCatalog, ObjectsAndIdsMatchTheReferenceCatalogue) {
  const auto reference = ReadReferenceCsv("catalog.csv");
  ASSERT_FALSE(reference.empty()) << CYLHON_DATA_DIR << "/sh3d/catalog.csv absent or empty";
  EXPECT_EQ(catalog_->entries.size(), reference.size());
  size_t renderable = 0;
  for (const AssetEntry& entry : catalog_->entries) renderable += entry.renderable;
  EXPECT_EQ(
      catalog_->Select("object", "", true).size() + catalog_->Select("human", "", true).size(),
      renderable);
  std::set<std::string> ids;
  for (const AssetEntry& entry : catalog_->entries) {
    EXPECT_TRUE(ids.insert(entry.id).second) << entry.id;
    EXPECT_EQ(entry.id.find_first_of(" ,"), std::string::npos) << entry.id;
    EXPECT_EQ(entry.id.rfind(entry.library + "/", 0), 0u) << entry.id;
    EXPECT_GT(entry.width_m, 0) << entry.id;
    EXPECT_GT(entry.height_m, 0) << entry.id;
    EXPECT_FALSE(entry.licence.empty()) << entry.id;
    EXPECT_TRUE(fs::is_regular_file(entry.model_path)) << entry.model_path;
  }
  // Per library: the same entries in the same order (names, sizes, rotations) as catalog.csv.
  std::map<std::string, std::vector<const AssetEntry*>> by_library;
  for (const AssetEntry& entry : catalog_->entries) by_library[entry.library].push_back(&entry);
  std::map<std::string, size_t> next;
  for (const auto& row : reference) {
    const std::string& library = row.at("source");
    ASSERT_LT(next[library], by_library[library].size()) << library;
    const AssetEntry& entry = *by_library[library][next[library]++];
    EXPECT_EQ(entry.name, row.at("name")) << entry.id;
    EXPECT_NEAR(entry.width_m * 100, std::stod(row.at("width_cm")), 1e-6) << entry.id;
    EXPECT_NEAR(entry.depth_m * 100, std::stod(row.at("depth_cm")), 1e-6) << entry.id;
    EXPECT_NEAR(entry.height_m * 100, std::stod(row.at("height_cm")), 1e-6) << entry.id;
    const std::string elevation = row.at("elevation_cm");
    EXPECT_NEAR(entry.elevation_m * 100, elevation.empty() ? 0.0 : std::stod(elevation), 1e-6);
    EXPECT_EQ(entry.model_rotation.isIdentity(), row.at("model_rotation").empty()) << entry.id;
    const bool has_faces =
        row.at("obj_triangles") != "0" || row.at("obj_quads") != "0" || row.at("obj_ngons") != "0";
    EXPECT_EQ(entry.renderable, has_faces) << entry.id;
  }
}

TEST_F(RealCatalog, SampledObjectsLoadAtCatalogueSize) {
  const std::vector<const AssetEntry*> objects = catalog_->Select("object", "", true);
  ASSERT_GT(objects.size(), 800u);
  int loaded = 0;
  for (size_t i = 0; i < objects.size();
       i += 25) {  // a deterministic sample (all of them take ~13 s)
    const AssetEntry& entry = *objects[i];
    const Mesh mesh = LoadAssetMesh(entry);
    Eigen::Vector3f low, high;
    Bounds(mesh, &low, &high);
    EXPECT_NEAR(high.x() - low.x(), entry.depth_m, 1e-3 + 1e-4 * entry.depth_m) << entry.id;
    EXPECT_NEAR(high.y() - low.y(), entry.width_m, 1e-3 + 1e-4 * entry.width_m) << entry.id;
    EXPECT_NEAR(high.z() - low.z(), entry.height_m, 1e-3 + 1e-4 * entry.height_m) << entry.id;
    EXPECT_NEAR(low.z(), entry.elevation_m, 1e-3) << entry.id;
    EXPECT_EQ(mesh.triangle_material.size(), mesh.triangles.size()) << entry.id;
    for (const int material : mesh.triangle_material) {
      ASSERT_LT(static_cast<size_t>(material), mesh.materials.size()) << entry.id;
    }
    ++loaded;
  }
  EXPECT_GT(loaded, 30);
}

TEST_F(RealCatalog, LightSourceMarkersAreNotSelectedAndDoNotLoad) {
  int markers = 0;
  for (const AssetEntry& entry : catalog_->entries) {
    if (entry.renderable) continue;
    ++markers;
    for (const AssetEntry* selected : catalog_->Select(entry.asset_class, "", true)) {
      EXPECT_NE(selected, &entry);
    }
    EXPECT_NE(ExpectThrowMessage([&] { LoadAssetMesh(entry); }).find(entry.model_path),
              std::string::npos);
  }
  EXPECT_GT(markers, 0);
}

TEST_F(RealCatalog, ReservedPoolIsKatorLegazScopiaAndTheDefaultMannequin) {
  std::set<std::string> reserved;
  for (const AssetEntry& entry : catalog_->entries) {
    if (entry.reserved) reserved.insert(entry.library + "|" + entry.name);
  }
  const std::set<std::string> expected{"KatorLegaz|Female", "KatorLegaz|Male",
                                       "Scopia|Mannequin male", "Scopia|Mannequin female",
                                       "default|Mannequin"};
  EXPECT_EQ(reserved, expected);
  for (const AssetEntry* person : catalog_->Select("human")) EXPECT_FALSE(person->reserved);
  EXPECT_EQ(catalog_->Select("human").size() + expected.size(),
            catalog_->Select("human", "", true).size());
}

TEST_F(RealCatalog, UnknownIdNamesIt) {
  const std::string message = ExpectThrowMessage([&] { catalog_->Get("Reallusion/nobody99"); });
  EXPECT_NE(message.find("Reallusion/nobody99"), std::string::npos);
}

TEST_F(RealCatalog, ReallusionPersonLoadsUprightCentredWithoutTwins) {
  const AssetEntry& person = catalog_->Get("Reallusion/female01");
  const auto start = std::chrono::steady_clock::now();
  const Mesh mesh = LoadAssetMesh(person);
  const double load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("LoadAssetMesh(%s): %.1f ms, %zu vertices, %zu triangles, %zu textures\n",
              person.id.c_str(), load_ms, mesh.vertices.size(), mesh.triangles.size(),
              mesh.textures.size());
  RecordProperty("load_ms", std::to_string(load_ms));
  Eigen::Vector3f low, high;
  Bounds(mesh, &low, &high);
  EXPECT_NEAR(high.z() - low.z(), person.height_m, 1e-4);
  EXPECT_NEAR(low.z(), 0.0, 1e-5);
  EXPECT_NEAR(high.x() - low.x(), person.depth_m, 1e-4);
  EXPECT_NEAR(high.y() - low.y(), person.width_m, 1e-4);
  EXPECT_NEAR(low.x() + high.x(), 0.0, 1e-4);
  EXPECT_NEAR(low.y() + high.y(), 0.0, 1e-4);
  EXPECT_FALSE(mesh.textures.empty());
  EXPECT_EQ(mesh.corner_uv.size(), 3 * mesh.triangles.size());
  // No duplicated triangles remain (the OBJ stores every triangle twice).
  std::set<std::array<int, 3>> keys;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    std::array<int, 3> key{t[0], t[1], t[2]};
    std::sort(key.begin(), key.end());
    EXPECT_TRUE(keys.insert(key).second);
  }
  for (const auto& row : ReadReferenceCsv("catalog.csv")) {
    if (row.at("source") == "Reallusion" && row.at("id") == "1") {
      EXPECT_EQ(mesh.triangles.size(),
                std::stoul(row.at("obj_triangles")) - std::stoul(row.at("obj_duplicate_faces")));
    }
  }
}

TEST_F(RealCatalog, EveryPersonLoadsAtCatalogueSizeFacingPlusX) {
  int standing_checked = 0, sitting_checked = 0;
  for (const AssetEntry* person : catalog_->Select("human", "", true)) {
    const Mesh mesh = LoadAssetMesh(*person);
    Eigen::Vector3f low, high;
    Bounds(mesh, &low, &high);
    EXPECT_NEAR(high.z() - low.z(), person->height_m, 1e-3) << person->id;
    EXPECT_NEAR(high.x() - low.x(), person->depth_m, 1e-3) << person->id;
    EXPECT_NEAR(high.y() - low.y(), person->width_m, 1e-3) << person->id;
    EXPECT_NEAR(low.z(), person->elevation_m, 1e-4) << person->id;
    EXPECT_NEAR(low.x() + high.x(), 0.0, 1e-4) << person->id;
    EXPECT_NEAR(low.y() + high.y(), 0.0, 1e-4) << person->id;
    if (person->library != "Reallusion") continue;
    // Front = +x. Standing: the toes (bottom 3 %) stick out in front of the shins (10-15 % of the
    // height) further than the heels behind them. Sitting: the knees (30-50 %) are in front of the
    // head.
    const float height = high.z() - low.z();
    if (person->pose == "standing" || person->pose == "holding") {
      const Band feet = BandOf(mesh, low.z(), height, 0.0f, 0.03f);
      const Band shins = BandOf(mesh, low.z(), height, 0.10f, 0.15f);
      EXPECT_GT(feet.max_x - shins.max_x, shins.min_x - feet.min_x + 0.03f) << person->id;
      ++standing_checked;
    } else if (person->pose == "sitting") {
      const Band knees = BandOf(mesh, low.z(), height, 0.30f, 0.50f);
      const Band head = BandOf(mesh, low.z(), height, 0.88f, 1.0f);
      EXPECT_GT(knees.mean_x, head.mean_x) << person->id;
      ++sitting_checked;
    }
  }
  EXPECT_GT(standing_checked, 0);
  EXPECT_GT(sitting_checked, 0);
}

}  // namespace
}  // namespace cylhon
