// The body model: MakeHuman 1.1's CC0 data as a parametric, posable, dressed person.
//
//   auto model = body::BodyModel::Load();                  // data/makehuman, unpacked by the build
//   body::Subject person = body::DrawSubject(seed);         // sliders + suit, shoes, hair, colours
//   body::PoseSpec pose = body::PoseSpec::Draw(body::PoseFamily::kWalking, seed);
//   body::BodyMesh mesh = model->Build(person, pose);       // metres, z up, front +x, feet on z =
//   0
//
// Macro sliders morph the base mesh through the weighted targets; joints are means of joint
// vertices of the morphed mesh; linear blend skinning with the CC0 weights poses it (BVH files or
// the pose generator); garments and hair are fitted with their .mhclo on the morphed rest body and
// skinned with it; body faces under clothes are hidden as the garments' delete_verts say. Formats
// and arithmetic: docs/MAKEHUMAN.md. The model knows nothing of the simulator that renders it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cylhon::body {

/// \brief MakeHuman's macro sliders (0..1, default 0.5) and race weights (kept summing to 1).
struct BodyShape {
  double gender = 0.5;  // 0 female .. 1 male
  double age = 0.5;     // 0.5 = 25 years .. 1 = 90 years (adults only: no child targets)
  double muscle = 0.5;  // 0 minimal .. 1 maximal muscle
  double weight = 0.5;  // 0 thin .. 1 heavy
  double height = 0.5;  // 0 short .. 1 tall
  double african = 1.0 / 3, asian = 1.0 / 3, caucasian = 1.0 / 3;  // ethnic target weights
  double AgeYears() const { return 25.0 + 130.0 * (age - 0.5); }
  /// \brief Throws cylhon::Error naming the slider that is out of range.
  void Check() const;
};

/// \brief What a person is doing: a BVH file of the data, or a generated family.
enum class PoseFamily {
  kRest,         // MakeHuman's A-pose
  kBvh,          // one of the 15 CC0 BVH poses (PoseSpec::bvh)
  kStanding,     // standing idle, arm variety
  kWalking,      // gait phase φ and stride
  kSitting,      // on a seat of height h
  kBending,      // bending down to pick something up
  kReachingUp,   // one or both arms up to a shelf
  kCrouching,    // knees bent deep, heels up
  kArmsCrossed,  // forearms crossed before the chest
  kPhone,        // one hand at the ear
  kCarrying,     // both forearms forward holding a box (the box is the scene's)
  kLeaning,      // leaning sideways (shoulder or hand on furniture)
};
const char* PoseFamilyName(PoseFamily family);
/// \brief "walking" -> kWalking; throws cylhon::Error listing the names on an unknown one.
PoseFamily ParsePoseFamily(const std::string& name);
/// \brief The generated families (everything but kRest and kBvh), in declaration order.
std::vector<PoseFamily> GeneratedPoseFamilies();
/// \brief The BVH poses of the data (file stems, sorted), tpose excluded.
std::vector<std::string> BvhPoseNames();

/// \brief One pose: the family and its few parameters (each family reads only its own).
struct PoseSpec {
  PoseFamily family = PoseFamily::kRest;
  std::string bvh;              // kBvh: file stem under poses/, e.g. "sit01"
  double phase = 0;             // walking: gait phase in [0, 1) (0: left heel strike)
  double stride_m = 0.65;       // walking: step length (m)
  double seat_height_m = 0.45;  // sitting: seat surface above the floor (m)
  double amount = 0.5;          // bending, crouching, reaching, leaning: depth of the motion, 0..1
  double arm_spread_deg = 8;    // standing: arms away from the body (abduction)
  double arm_swing_deg = 0;     // standing: arms forward (+) or back (−)
  double elbow_deg = 10;        // standing: elbow flexion
  int side = 1;                 // phone, reaching, leaning, idle asymmetry: +1 left, −1 right
  double head_yaw_deg = 0;      // every family: head turned left (+) or right (−)
  double box_size_m = 0.35;     // carrying: box width between the hands (m)

  /// \brief Parameters of `family` drawn within joint limits from `seed` (kBvh: one of the files).
  static PoseSpec Draw(PoseFamily family, uint64_t seed);
  /// \brief e.g. "walking phase 0.25 stride 0.62 m".
  std::string Describe() const;
};

/// \brief What a subject wears (garment folder names of the data; "" for none) and its colours.
struct Outfit {
  std::string suit, shoes, hair, hat;
  Eigen::Vector3f skin_rgb{0.59f, 0.44f, 0.34f};
  Eigen::Vector3f top_rgb{0.5f, 0.5f, 0.5f}, bottom_rgb{0.3f, 0.3f, 0.4f};
  Eigen::Vector3f shoes_rgb{0.15f, 0.12f, 0.1f}, hair_rgb{0.2f, 0.15f, 0.1f},
      hat_rgb{0.1f, 0.1f, 0.1f};
  bool thumb_colours = false;  // the suit in its own colours (its thumbnail's upper/lower halves)
};

/// \brief A person: body sliders + garments + hair, with a stable id.
struct Subject {
  std::string id;  // "mh-<16 hex digits>" of the sliders and outfit
  BodyShape shape;
  Outfit outfit;
  /// \brief One line, e.g. "female 34 y 1.63 m, average build, female_casualsuit02, bob01 hair".
  std::string Description() const;
};

/// \brief The ranges DrawSubject samples from.
struct SubjectRanges {
  double slider_min = 0.3, slider_max = 0.7;   // muscle and weight (plausible people)
  double height_min = 0.35, height_max = 0.6;  // men 162–187 cm, women 148–173 cm
  double age_min = 0.5, age_max = 0.85;        // 25 .. 70 years
  double hat_probability = 0.1;
};
/// \brief A subject drawn from `seed`: sliders, a gender-matched suit, shoes, hair, skin tone
/// across the race mix, garment colours from the garments' own thumbnails or a clothing palette.
Subject DrawSubject(uint64_t seed, const SubjectRanges& ranges = {});
/// \brief The stable id of the sliders and outfit (what DrawSubject stores in Subject::id).
std::string SubjectId(const BodyShape& shape, const Outfit& outfit);

/// \brief A posed, dressed person in the BODY FRAME: metres, z up, the person's front +x, left +y,
/// lowest point on z = 0, the pelvis above the origin. Helpers and hidden faces are left out.
struct BodyMesh {
  struct Part {
    std::string name;  // "skin", the garment or hair folder name
    Eigen::Vector3f rgb;
    std::string kind;  // "skin", "clothes" (suits, shoes, hats) or "hair"
  };
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> triangle_part;  // index into parts
  std::vector<Part> parts;
  std::vector<Eigen::Vector3f>
      bone_heads;  // every bone's posed head (BodyModel::Bone gives indices)
};

class BodyModel {
 public:
  /// \brief Loads the data folder ("" = DefaultDataDir()); throws cylhon::Error naming a missing
  /// file.
  static std::shared_ptr<const BodyModel> Load(const std::string& data_dir = "");
  /// \brief $CYLHON_MAKEHUMAN_DIR, else the build tree's copy of data/makehuman/makehuman.tar.xz.
  static std::string DefaultDataDir();

  /// \brief The posed, dressed body. Thread-safe; the rest body of the last few subjects is cached,
  /// so the frames of one session pay for morphing and garment fitting once.
  BodyMesh Build(const Subject& subject, const PoseSpec& pose) const;
  /// \brief The index of a bone of the skeleton (e.g. "pelvis", "wrist.L"); throws when unknown.
  int Bone(const std::string& name) const;

  struct Impl;
  explicit BodyModel(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace cylhon::body
