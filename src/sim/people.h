// MakeHuman people in the simulator: subjects drawn per session from a seeded generator,
// a pose per frame (a walking person's gait advances between frames), and the meshes that render
// them in the asset frame (metres, z up, front +x, footprint centred on the origin, feet on z = 0),
// with the props their pose needs: a stool under a seated person, the box a person carries.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "body/body.h"
#include "sim/mesh.h"

namespace cylhon {

/// \brief One MakeHuman person of a frame, ready to place: the body and its props, and its size.
struct PersonMeshes {
  std::vector<Mesh> meshes;  // [0] the person, then props (stool, box), all in the asset frame
  double radius_m = 0;       // footprint radius: half the larger horizontal extent (person + props)
  double height_m = 0;       // top of the person above the floor
};

/// \brief A piece of furniture a seated person sits on instead of the stool: its mesh in the asset
/// frame (front +x, footprint centred, on the floor) and where its seat is.
struct Seat {
  std::string asset_id;
  std::shared_ptr<const Mesh> mesh;
  double height_m = 0;                                  // top of the seat above the floor
  Eigen::Vector2f centre = Eigen::Vector2f::Zero();     // seat centre in the asset frame (x, y)
};

/// \brief The seat of a chair, armchair or sofa mesh: vertical rays over the middle of its
/// footprint (the inner half of its depth, the inner third of its width), the top hit below 0.7 m
/// of each; height = their median, centre = their mean. False when fewer than a quarter of the
/// rays find a surface there (no seat to sit on).
bool MeasureSeat(const Mesh& mesh, Seat* seat);

class People {
 public:
  /// \brief The body model of `data_dir` ("" = the build's unpacked copy), loaded once per folder.
  static std::shared_ptr<const People> Load(const std::string& data_dir);

  /// \brief Subject `index` of a side of the people split ("train", "test", "all"): the same person
  /// for every dataset of that side, never one of another side (independent seeds, so no body shape
  /// is in two splits).
  static body::Subject Subject(const std::string& side, int index);

  /// \brief The pose of every frame of a session of `family`, its parameters drawn from `seed`;
  /// walking advances the gait phase by `phase_per_frame` each frame.
  static std::vector<body::PoseSpec> SessionPoses(body::PoseFamily family, int frames,
                                                  double phase_per_frame, uint64_t seed);

  /// \brief The person and props of one frame in the asset frame. A seated person sits on `seat`
  /// when one is given (the pose's seat_height_m should be its height), else on a stool.
  PersonMeshes Build(const body::Subject& subject, const body::PoseSpec& pose,
                     const Seat* seat = nullptr) const;

  const body::BodyModel& model() const { return *model_; }

 private:
  std::shared_ptr<const body::BodyModel> model_;
};

/// \brief {"standing", "walking", "bvh"} -> families; throws cylhon::Error naming `key` on an unknown
/// one or an empty list.
std::vector<body::PoseFamily> ParsePoseFamilies(const std::vector<std::string>& names,
                                               const std::string& key);

}  // namespace cylhon
