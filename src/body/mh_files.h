// Readers of the MakeHuman 1.1 data files the body model uses (formats: docs/MAKEHUMAN.md). Plain
// values in MakeHuman's own frame and units: decimetres, +Y up, facing +Z, the character's left +X.
// Every reader throws cylhon::Error naming the file and line on a malformed or missing file.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

namespace cylhon::body {

/// \brief An OBJ of quads (base.obj, garments, proxies): positions and 0-based quad corners.
struct QuadMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<int, 4>> quads;
  std::vector<int> quad_group;      // index into groups, one per quad (-1 when the OBJ has no `g`)
  std::vector<std::string> groups;  // `g` names in order of appearance
};
QuadMesh ReadQuadObj(const std::string& path);

/// \brief A sparse morph target: vertex index -> delta (dm).
struct Target {
  std::vector<int> vertex;
  std::vector<Eigen::Vector3f> delta;
};
Target ReadTarget(const std::string& path);

/// \brief default.mhskel: bones (head/tail joint names, parent), joints (vertex lists).
struct SkeletonFile {
  struct Bone {
    std::string name, parent;  // parent "" for the root
    std::string head_joint, tail_joint;
  };
  std::vector<Bone> bones;                                 // parents before children
  std::map<std::string, std::vector<int>> joint_vertices;  // joint name -> vertex indices
};
SkeletonFile ReadSkeleton(const std::string& path);

/// \brief An .mhw weights file: bone name -> (vertex, weight) pairs, as stored (not normalised).
using WeightsFile = std::map<std::string, std::vector<std::pair<int, float>>>;
WeightsFile ReadWeights(const std::string& path);

/// \brief One frame of a BVH file, as stored: joints in file order with their channels' values.
struct BvhFile {
  struct Joint {
    std::string name;
    int parent = -1;                    // index into joints
    Eigen::Vector3d offset;             // OFFSET (file units and axes)
    std::vector<std::string> channels;  // e.g. Xposition ... Zrotation
    std::vector<double> values;         // frame 0's values of the channels
    std::vector<int> children;
  };
  std::vector<Joint> joints;
};
BvhFile ReadBvh(const std::string& path);

/// \brief A .mhclo (garment, hair) or .proxy file: how each of its OBJ's vertices follows the body.
struct ClothFile {
  std::string name;
  std::string obj_file;      // absolute path of the garment OBJ
  std::string weights_file;  // absolute path of vertexboneweights_file, or ""
  int z_depth = 50;
  struct Scale {
    int vertex_a = -1, vertex_b = -1;
    double reference = 0;  // scale along the axis = |B[a] - B[b]| / reference; a = -1: none
  };
  std::array<Scale, 3> scale;  // x, y, z
  struct Ref {
    std::array<int, 3> vertex{{0, 0, 0}};
    Eigen::Vector3f weight{1, 0, 0};
    Eigen::Vector3f offset{0, 0, 0};
    bool single = false;  // one body vertex, weight 1, no offset
  };
  std::vector<Ref> refs;             // one per garment OBJ vertex
  std::vector<int> delete_vertices;  // body vertices this garment hides (ranges expanded)
};
ClothFile ReadCloth(const std::string& path);

/// \brief The median colour (0..1 RGB) of the opaque pixels of a .thumb PNG; `part` picks the upper
/// or lower half of the opaque rows (0 all, 1 upper, 2 lower). Throws when unreadable.
Eigen::Vector3f ThumbColour(const std::string& path, int part = 0);

}  // namespace cylhon::body
