// The Sweet Home 3D asset library (DESIGN §4.1, "Assets"): the furniture catalogue of the
// Debian packages sweethome3d + sweethome3d-furniture, unpacked into a cache by
// scripts/fetch_assets.sh, parsed into AssetEntry records (30 people in 4 poses, ~890 objects) and
// imported as Mesh in the asset frame.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/mesh.h"

namespace cylhon {

/// \brief One catalogue piece (a person or an object) with its catalogue size and model file.
struct AssetEntry {
  std::string id;       // stable unique id, "<library>/<catalog id or name>" (no spaces/commas)
  std::string library;  // "default", "Reallusion", "KatorLegaz", "Scopia", ... (from the archive)
  std::string name, category;
  std::string asset_class;  // "human" or "object"
  std::string pose;         // humans: "standing" | "holding" | "sitting" | "lying"; objects: ""
  double width_m = 0, depth_m = 0, height_m = 0, elevation_m = 0;  // catalogue size (cm -> m)
  Eigen::Matrix3d model_rotation = Eigen::Matrix3d::Identity();  // row-major 3x3 from the catalogue
  std::string model_path;  // absolute path of the OBJ in the cache
  std::string licence;
  bool reserved = false;  // KatorLegaz, Scopia and the default Mannequin: unseen-library test pool
                          // (people only: those libraries' objects are not reserved)
  // false when the model has no faces (the 8 default "light source" markers, line-only OBJs):
  // Select() skips them and LoadAssetMesh() throws.
  bool renderable = true;
};

/// \brief The whole catalogue, in a stable order (library, then catalogue order).
struct AssetCatalog {
  std::vector<AssetEntry> entries;
  /// The entry with this id; throws cylhon::Error naming the unknown id.
  const AssetEntry& Get(const std::string& id) const;
  /// Entries of a class ("human" / "object"), optionally of one pose ("" = any; exact match, so
  /// "standing" excludes "holding"); reserved entries only when include_reserved; never the
  /// non-renderable ones. In catalogue order.
  std::vector<const AssetEntry*> Select(const std::string& asset_class,
                                        const std::string& pose = "",
                                        bool include_reserved = false) const;
};

/// \brief Parses the catalogue of an unpacked cache.
/// Throws cylhon::Error("<cache>: asset cache missing; run scripts/fetch_assets.sh <cache>") when
/// absent.
AssetCatalog LoadAssetCatalog(const std::string& cache_dir);

/// \brief Default cache: $CYLHON_ASSET_CACHE or "<source dir>/cache/assets".
std::string DefaultAssetCache();

/// \brief The mesh in the ASSET FRAME: metres, z up, the footprint (bounding box) centred on the
/// origin in x,y, lowest vertex at z = elevation_m, the model's FRONT facing +x (azimuth 0°), so
/// placing it with yaw θ about z makes its frontal direction θ. Triangulated, duplicated triangles
/// removed, modelRotation applied, each axis scaled to the catalogue size: extent along x = depth_m
/// (front-back), along y = width_m (side to side), along z = height_m. Materials: MTL diffuse
/// colour Kd + map_Kd texture (Texture rows as in the image file, row 0 at the top, RGB). corner_uv
/// holds (u, 1 - v_obj): V is ALREADY FLIPPED, so a sampler reads texel column = u * width, row = v
/// * height directly (both wrapped: UVs lie far outside [0,1]). corner_uv has 3 entries per
/// triangle when any face of the OBJ has texture coordinates ((0, 0) for corners without), else it
/// is empty. Textures are shared between materials of one mesh (by file). OBJs without MTL (or
/// faces without a material) get a default grey material. Throws cylhon::Error naming the file on a
/// bad/missing OBJ.
Mesh LoadAssetMesh(const AssetEntry& entry);

}  // namespace cylhon
