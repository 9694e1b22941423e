#include "sim/scene.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "core/error.h"
#include "core/rng.h"
#include "sim/shapes.h"

namespace cylhon {

const OptionsBinding<SceneOptions>& SceneOptionsBinding() {
  static const auto* binding = [] {
    auto* b = new OptionsBinding<SceneOptions>(
        "scene", "the room, the subject's motion, clutter and body-shape jitter (DESIGN 4.2)");
    b->Real("room_width_m", &SceneOptions::room_width_m, 1.0, 50.0, "room extent along x (m)")
        .Real("room_depth_m", &SceneOptions::room_depth_m, 1.0, 50.0, "room extent along y (m)")
        .Real("room_height_m", &SceneOptions::room_height_m, 1.0, 20.0, "wall height (m)")
        .Real("subject_area_radius_m", &SceneOptions::subject_area_radius_m, 0.0, 5.0,
              "the subject stays within this distance of the centre (m)")
        .Real("turn_deg_per_frame", &SceneOptions::turn_deg_per_frame, 0.0, 180.0,
              "mean yaw change between frames of a session (deg)")
        .Real("step_m_per_frame", &SceneOptions::step_m_per_frame, 0.0, 2.0,
              "mean walk between frames of a session (m)")
        .Real("height_jitter", &SceneOptions::height_jitter, 0.0, 0.5,
              "subject height scale drawn in [1 - h, 1 + h]")
        .Real("girth_jitter", &SceneOptions::girth_jitter, 0.0, 0.5,
              "subject girth scale drawn in [1 - g, 1 + g]")
        .Int("clutter_min", &SceneOptions::clutter_min, 0, 100,
             "fewest clutter objects per session")
        .Int("clutter_max", &SceneOptions::clutter_max, 0, 100, "most clutter objects per session")
        .Real("clutter_area_radius_m", &SceneOptions::clutter_area_radius_m, 0.0, 20.0,
              "clutter lies within this distance of the centre (m)")
        .Real("clutter_clearance_m", &SceneOptions::clutter_clearance_m, 0.0, 5.0,
              "gap between footprints (m)")
        .Real("clutter_max_radius_m", &SceneOptions::clutter_max_radius_m, 0.05, 5.0,
              "largest footprint radius of a clutter asset (m)")
        .Int("adjacent_clutter", &SceneOptions::adjacent_clutter, 0, 100,
             "of the clutter, this many stand right beside the subject's area (furniture near "
             "people)")
        .Real("adjacent_gap_min_m", &SceneOptions::adjacent_gap_min_m, 0.0, 5.0,
              "adjacent clutter: smallest gap between its footprint and the subject's area (m)")
        .Real("adjacent_gap_max_m", &SceneOptions::adjacent_gap_max_m, 0.0, 5.0,
              "adjacent clutter: largest gap (m)")
        .Real("adjacent_in_view_share", &SceneOptions::adjacent_in_view_share, 0.0, 1.0,
              "of the adjacent pieces, this share stands between the subject and a Kinect (toward "
              "its azimuth, within 15 deg): furniture hiding part of the person from one Kinect")
        .Real("adjacent_min_height_m", &SceneOptions::adjacent_min_height_m, 0.0, 5.0,
              "adjacent pieces are drawn among the clutter assets at least this tall (m; 0: any), "
              "e.g. wardrobes and shelves that hide part of a person")
        .Int("extra_people_min", &SceneOptions::extra_people_min, 0, 8,
             "human sessions: fewest further MakeHuman people in the room (placed like clutter; "
             "labelled human)")
        .Int("extra_people_max", &SceneOptions::extra_people_max, 0, 8,
             "human sessions: most further MakeHuman people")
        .Real("extra_people_beside_share", &SceneOptions::extra_people_beside_share, 0.0, 1.0,
              "of the further people, this share stands right beside a person already placed "
              "(the subject or a further person): people nearly touching")
        .Real("extra_people_beside_gap_max_m", &SceneOptions::extra_people_beside_gap_max_m, 0.0,
              1.0, "people placed beside another: largest gap between the two footprints (m)")
        .Flag("clutter_in_object_sessions", &SceneOptions::clutter_in_object_sessions,
              "clutter also in the sessions whose subject is an object (false: only around people, "
              "so the object sessions keep one negative per frame)")
        .Text("seat_ids", &SceneOptions::seat_ids,
              "comma list of chair/armchair/sofa asset ids: a seated MakeHuman person sits on one "
              "(drawn per session; its measured seat height sets the pose); empty: a stool")
        .Check([](const SceneOptions& o) {
          if (o.clutter_min > o.clutter_max) return std::string("clutter_min exceeds clutter_max");
          if (o.adjacent_gap_min_m > o.adjacent_gap_max_m)
            return std::string("adjacent_gap_min_m exceeds adjacent_gap_max_m");
          if (o.extra_people_min > o.extra_people_max)
            return std::string("extra_people_min exceeds extra_people_max");
          return std::string();
        });
    return b;
  }();
  return *binding;
}

namespace {

AssetEntry GeneratedEntry(const std::string& name, const std::string& asset_class,
                          const std::string& pose, double width, double depth, double height) {
  AssetEntry entry;
  entry.id = "generated/" + name;
  entry.library = "generated";
  entry.name = name;
  entry.category = asset_class == "human" ? "People" : "Generated";
  entry.asset_class = asset_class;
  entry.pose = pose;
  entry.width_m = width;
  entry.depth_m = depth;
  entry.height_m = height;
  entry.licence = "generated";
  return entry;
}

Mesh GeneratedMesh(const AssetEntry& entry) {
  if (entry.asset_class == "human") {
    Mesh mesh = MakeTestPerson(static_cast<float>(entry.height_m));
    mesh.id = entry.id;
    return mesh;
  }
  const float x = static_cast<float>(entry.depth_m / 2), y = static_cast<float>(entry.width_m / 2);
  Mesh mesh = MakeBox(entry.id, {-x, -y, 0}, {x, y, static_cast<float>(entry.height_m)},
                      Eigen::Vector3f(0.55f, 0.4f, 0.25f));
  return mesh;
}

}  // namespace

std::shared_ptr<AssetSource> AssetSource::FromCache(const std::string& cache_dir) {
  auto source = std::make_shared<AssetSource>();
  source->catalog_ = LoadAssetCatalog(cache_dir);
  return source;
}

std::shared_ptr<AssetSource> AssetSource::Generated() {
  auto source = std::make_shared<AssetSource>();
  auto& entries = source->catalog_.entries;
  const double heights[] = {1.58, 1.66, 1.72, 1.78, 1.85, 1.9};
  for (int i = 0; i < 6; ++i) {
    entries.push_back(GeneratedEntry("person" + std::to_string(i + 1), "human", "standing", 0.54,
                                     0.3, heights[i]));
  }
  for (int i = 0; i < 3; ++i) {
    entries.push_back(GeneratedEntry("holding" + std::to_string(i + 1), "human", "holding", 0.54,
                                     0.3, heights[i + 2]));
  }
  entries.push_back(GeneratedEntry("table", "object", "", 1.2, 0.8, 0.75));
  entries.push_back(GeneratedEntry("chair", "object", "", 0.45, 0.45, 0.9));
  entries.push_back(GeneratedEntry("cabinet", "object", "", 0.6, 0.4, 1.2));
  entries.push_back(GeneratedEntry("shelf", "object", "", 0.8, 0.3, 1.8));
  entries.push_back(GeneratedEntry("column", "object", "", 0.3, 0.3, 1.7));
  return source;
}

std::shared_ptr<const Mesh> AssetSource::MeshOf(const AssetEntry& entry) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = meshes_.find(entry.id); it != meshes_.end()) return it->second;
  }
  auto mesh = std::make_shared<const Mesh>(entry.library == "generated" ? GeneratedMesh(entry)
                                                                        : LoadAssetMesh(entry));
  std::lock_guard<std::mutex> lock(mutex_);
  meshes_.emplace(entry.id, mesh);
  return mesh;
}

Placement Place(const AssetEntry& entry, double x_m, double y_m, double yaw_deg, double girth_scale,
                double height_scale) {
  Placement placement;
  placement.asset_id = entry.id;
  placement.x_m = x_m;
  placement.y_m = y_m;
  placement.yaw_deg = yaw_deg;
  placement.girth_scale = girth_scale;
  placement.height_scale = height_scale;
  placement.radius_m = 0.5 * std::max(entry.width_m, entry.depth_m) * girth_scale;
  placement.height_m = (entry.elevation_m + entry.height_m) * height_scale;
  if (entry.asset_class == "human") placement.pose = entry.pose;
  return placement;
}

Mesh RoomMesh(const SceneOptions& options) {
  return MakeRoom(static_cast<float>(options.room_width_m),
                  static_cast<float>(options.room_depth_m),
                  static_cast<float>(options.room_height_m));
}

Scene ComposeScene(const SceneOptions& options, const AssetSource& assets, const Placement& subject,
                   const std::vector<Placement>& clutter, const Mesh* room,
                   const std::vector<Mesh>* subject_meshes) {
  Scene scene;
  scene.meshes.push_back(room != nullptr ? *room : RoomMesh(options));
  const auto add = [&](const Placement& placement, const Mesh* prebuilt) {
    Mesh mesh =
        prebuilt != nullptr ? *prebuilt : *assets.MeshOf(assets.catalog().Get(placement.asset_id));
    PlaceMesh(&mesh, placement.yaw_deg, placement.x_m, placement.y_m, placement.girth_scale,
              placement.height_scale);
    scene.meshes.push_back(std::move(mesh));
  };
  add(subject, subject_meshes != nullptr ? &subject_meshes->front() : nullptr);
  scene.subject_mesh = 1;
  for (const Placement& placement : clutter) add(placement, nullptr);
  if (subject_meshes != nullptr)
    for (size_t i = 1; i < subject_meshes->size(); ++i) add(subject, &(*subject_meshes)[i]);
  return scene;
}

namespace {

/// Whether a footprint of `radius_m` at (x, y), `centre_distance_m` from the centre, stays
/// `centre_gap_m` off the keep-out disk and clutter_clearance_m off every placement of `others`.
bool FootprintFree(const SceneOptions& options, double x_m, double y_m, double radius_m,
                   double centre_distance_m, double keep_out_radius_m, double centre_gap_m,
                   std::initializer_list<const std::vector<Placement>*> others) {
  if (!(centre_distance_m >= keep_out_radius_m + radius_m + centre_gap_m)) return false;
  for (const std::vector<Placement>* placements : others)
    for (const Placement& other : *placements)
      if (!(std::hypot(x_m - other.x_m, y_m - other.y_m) >=
            radius_m + other.radius_m + options.clutter_clearance_m))
        return false;
  return true;
}

}  // namespace

std::vector<Placement> PlaceClutter(const SceneOptions& options,
                                    const std::vector<const AssetEntry*>& pool, int count,
                                    double keep_out_radius_m, uint64_t seed,
                                    const std::vector<Placement>& occupied,
                                    const std::vector<double>& kinect_azimuths_deg) {
  std::vector<const AssetEntry*> small;
  for (const AssetEntry* entry : pool) {
    if (0.5 * std::max(entry->width_m, entry->depth_m) <= options.clutter_max_radius_m) {
      small.push_back(entry);
    }
  }
  std::vector<Placement> placed;
  if (small.empty() || count <= 0) return placed;
  Rng rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<const AssetEntry*> tall;
  for (const AssetEntry* entry : small)
    if (entry->height_m >= options.adjacent_min_height_m) tall.push_back(entry);
  for (int k = 0; k < count; ++k) {
    // The first adjacent_clutter pieces stand just outside the subject's area (furniture beside a
    // person, or between the person and a Kinect); the rest anywhere in the clutter area.
    const bool adjacent = k < options.adjacent_clutter;
    const std::vector<const AssetEntry*>& from =
        adjacent && options.adjacent_min_height_m > 0 && !tall.empty() ? tall : small;
    const AssetEntry& entry = *from[static_cast<size_t>(unit(rng) * from.size()) % from.size()];
    for (int attempt = 0; attempt < 200; ++attempt) {
      double r = options.clutter_area_radius_m * std::sqrt(unit(rng));
      double a = 2 * M_PI * unit(rng);
      // Drawn only when asked for, so configs without it keep their draws.
      if (adjacent && options.adjacent_in_view_share > 0 && !kinect_azimuths_deg.empty() &&
          unit(rng) < options.adjacent_in_view_share) {
        const double toward =
            kinect_azimuths_deg[static_cast<size_t>(unit(rng) * kinect_azimuths_deg.size()) %
                                kinect_azimuths_deg.size()];
        a = (toward + 15.0 * (2 * unit(rng) - 1)) * M_PI / 180.0;
      }
      if (adjacent) {
        const double gap = options.adjacent_gap_min_m +
                           unit(rng) * (options.adjacent_gap_max_m - options.adjacent_gap_min_m);
        r = keep_out_radius_m + 0.5 * std::max(entry.width_m, entry.depth_m) + gap;
      }
      const Placement candidate =
          Place(entry, r * std::cos(a), r * std::sin(a), 360.0 * unit(rng), 1.0, 1.0);
      const double centre_gap =
          adjacent ? options.adjacent_gap_min_m - 1e-9 : options.clutter_clearance_m;
      if (FootprintFree(options, candidate.x_m, candidate.y_m, candidate.radius_m,
                        std::hypot(candidate.x_m, candidate.y_m), keep_out_radius_m, centre_gap,
                        {&placed, &occupied})) {
        placed.push_back(candidate);
        break;
      }
    }
  }
  return placed;
}

bool FindFreeSpot(const SceneOptions& options, double radius_m, double keep_out_radius_m,
                  const std::vector<Placement>& occupied, uint64_t rng_seed, double* x_m,
                  double* y_m) {
  Rng rng(rng_seed);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int attempt = 0; attempt < 200; ++attempt) {
    const double r = options.clutter_area_radius_m * std::sqrt(unit(rng)), a = 2 * M_PI * unit(rng);
    const double x = r * std::cos(a), y = r * std::sin(a);
    if (FootprintFree(options, x, y, radius_m, r, keep_out_radius_m, options.clutter_clearance_m,
                      {&occupied})) {
      *x_m = x, *y_m = y;
      return true;
    }
  }
  return false;
}

bool FindSpotBeside(const SceneOptions& options, double radius_m,
                    const std::vector<Placement>& anchors, double gap_max_m, uint64_t rng_seed,
                    double* x_m, double* y_m) {
  if (anchors.empty()) return false;
  Rng rng(rng_seed);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int attempt = 0; attempt < 200; ++attempt) {
    const Placement& anchor =
        anchors[static_cast<size_t>(unit(rng) * anchors.size()) % anchors.size()];
    const double distance = anchor.radius_m + radius_m + gap_max_m * unit(rng);
    const double a = 2 * M_PI * unit(rng);
    const double x = anchor.x_m + distance * std::cos(a), y = anchor.y_m + distance * std::sin(a);
    if (!(std::hypot(x, y) + radius_m <= options.clutter_area_radius_m)) continue;
    bool free = true;
    for (const Placement& other : anchors)
      free = free && std::hypot(x - other.x_m, y - other.y_m) >= radius_m + other.radius_m - 1e-9;
    if (free) {
      *x_m = x, *y_m = y;
      return true;
    }
  }
  return false;
}

int AddPlacedMeshes(Scene* scene, const Placement& placement, const std::vector<Mesh>& meshes) {
  const int first = static_cast<int>(scene->meshes.size());
  for (Mesh mesh : meshes) {
    PlaceMesh(&mesh, placement.yaw_deg, placement.x_m, placement.y_m, placement.girth_scale,
              placement.height_scale);
    scene->meshes.push_back(std::move(mesh));
  }
  return first;
}

}  // namespace cylhon
