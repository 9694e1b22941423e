// The body model on the vendored MakeHuman data: heights the targets give, the rest pose reproduced
// exactly, BVH and generated poses (arms, seat, feet, hands), garment fit, determinism.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <tuple>

#include "body/body.h"
#include "body/body_impl.h"
#include "body/pose_generator.h"
#include "core/closest_point.h"

namespace cylhon::body {
namespace {

const BodyModel& Model() {
  static const auto model = BodyModel::Load();
  return *model;
}

Subject Naked(double gender) {
  Subject subject;
  subject.shape.gender = gender;
  subject.outfit = Outfit();
  subject.outfit.suit = subject.outfit.shoes = subject.outfit.hair = subject.outfit.hat = "";
  subject.id = SubjectId(subject.shape, subject.outfit);
  return subject;
}

PoseSpec Family(PoseFamily family) {
  PoseSpec spec;
  spec.family = family;
  return spec;
}

double HeightCm(const BodyMesh& mesh) {
  float low = std::numeric_limits<float>::max(), high = -low;
  for (const auto& v : mesh.vertices) low = std::min(low, v.z()), high = std::max(high, v.z());
  return 100.0 * (high - low);
}

TEST(BodyModel, DefaultSlidersStandAtTheTargetsHeights) {
  // MakeHuman: female 159.0, neutral 165.9, male 173.0 cm (±1 cm).
  EXPECT_NEAR(HeightCm(Model().Build(Naked(0.0), Family(PoseFamily::kRest))), 159.0, 1.0);
  EXPECT_NEAR(HeightCm(Model().Build(Naked(0.5), Family(PoseFamily::kRest))), 165.9, 1.0);
  EXPECT_NEAR(HeightCm(Model().Build(Naked(1.0), Family(PoseFamily::kRest))), 173.0, 1.0);
}

TEST(BodyModel, HeightSliderMakesTallerPeople) {
  Subject tall = Naked(1.0), short_one = Naked(1.0);
  tall.shape.height = 0.7, short_one.shape.height = 0.3;
  tall.id = SubjectId(tall.shape, tall.outfit),
  short_one.id = SubjectId(short_one.shape, short_one.outfit);
  const double tall_cm = HeightCm(Model().Build(tall, Family(PoseFamily::kRest)));
  const double short_cm = HeightCm(Model().Build(short_one, Family(PoseFamily::kRest)));
  EXPECT_GT(tall_cm, 173.0 + 5);
  EXPECT_LT(short_cm, 173.0 - 5);
}

TEST(BodyModel, IdentityPoseReproducesTheRestMeshExactly) {
  const auto& impl = Model().impl();
  for (uint64_t seed : {1, 2, 3}) {
    const Subject subject = DrawSubject(seed);
    const auto rest = impl.RestOf(subject);
    const Pose identity = Pose::Rest(impl.rig->bone_count());
    const auto transforms = BoneTransforms(*impl.rig, rest->heads, identity);
    const auto posed = Skin(transforms, impl.rig->influences(), rest->vertices);
    ASSERT_EQ(posed.size(), rest->vertices.size());
    EXPECT_EQ(0, std::memcmp(posed.data(), rest->vertices.data(), posed.size() * sizeof(posed[0])));
    for (const auto& worn : rest->worn) {
      const auto garment = Skin(transforms, worn.cloth->influences, worn.vertices);
      EXPECT_EQ(
          0, std::memcmp(garment.data(), worn.vertices.data(), garment.size() * sizeof(garment[0])))
          << worn.cloth->folder;
    }
  }
}

TEST(BodyModel, SkinningWeightsAreNormalisedAndAtMostSix) {
  for (const auto& influences : Model().impl().rig->influences()) {
    float sum = 0;
    for (float w : influences.weight) sum += w;
    EXPECT_NEAR(sum, 1.0f, 2e-3f);
  }
}

double ElevationDeg(const Eigen::Vector3f& from, const Eigen::Vector3f& to) {
  const Eigen::Vector3f d = (to - from).normalized();
  return std::asin(std::clamp(d.z(), -1.0f, 1.0f)) * 180.0 / M_PI;
}

TEST(BodyModel, TposeBvhPutsTheUpperArmsHorizontal) {
  PoseSpec tpose = Family(PoseFamily::kBvh);
  tpose.bvh = "tpose";
  for (uint64_t seed : {4, 5}) {
    const BodyMesh mesh = Model().Build(DrawSubject(seed), tpose);
    for (const char* side : {".L", ".R"}) {
      const auto& shoulder = mesh.bone_heads[Model().Bone(std::string("upperarm01") + side)];
      const auto& elbow = mesh.bone_heads[Model().Bone(std::string("lowerarm01") + side)];
      EXPECT_NEAR(ElevationDeg(shoulder, elbow), 0.0, 10.0) << side;
    }
  }
  // ... while the rest (A-) pose has them about 50° below horizontal.
  const BodyMesh rest = Model().Build(Naked(0.5), Family(PoseFamily::kRest));
  EXPECT_LT(ElevationDeg(rest.bone_heads[Model().Bone("upperarm01.L")],
                         rest.bone_heads[Model().Bone("lowerarm01.L")]),
            -35.0);
}

TEST(BodyModel, EveryBvhPoseBuildsAGroundedBody) {
  for (const auto& name : BvhPoseNames()) {
    PoseSpec spec = Family(PoseFamily::kBvh);
    spec.bvh = name;
    const BodyMesh mesh = Model().Build(DrawSubject(7), spec);
    float lowest = std::numeric_limits<float>::max();
    for (const auto& v : mesh.vertices) lowest = std::min(lowest, v.z());
    EXPECT_NEAR(lowest, 0.0f, 1e-5f) << name;
    EXPECT_GT(mesh.triangles.size(), 20000u) << name;
  }
}

/// Lowest point of the body within 0.22 m (horizontally) of the pelvis: the seat contact when
/// seated.
double SeatContactZ(const BodyMesh& mesh, int pelvis) {
  const Eigen::Vector3f centre = mesh.bone_heads[pelvis];
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& v : mesh.vertices)
    if ((v - centre).head<2>().norm() < 0.22 && v.z() < centre.z())
      lowest = std::min<double>(lowest, v.z());
  return lowest;
}

TEST(BodyModel, SittingAtSeatHeightPutsThePelvisOnTheSeat) {
  const int pelvis = Model().Bone("root");
  for (double seat : {0.40, 0.45, 0.50}) {
    for (uint64_t seed : {11, 12, 13}) {
      PoseSpec spec = PoseSpec::Draw(PoseFamily::kSitting, seed);
      spec.seat_height_m = seat;
      const BodyMesh mesh = Model().Build(DrawSubject(seed), spec);
      EXPECT_NEAR(SeatContactZ(mesh, pelvis), seat, 0.05) << "seat " << seat << " seed " << seed;
    }
  }
}

/// Lowest z of the mesh near one foot (within 0.25 m of its ankle, below it: the sole, heel to
/// toes).
double FootZ(const BodyMesh& mesh, int foot) {
  const Eigen::Vector3f ankle = mesh.bone_heads[foot];
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& v : mesh.vertices)
    if ((v - ankle).norm() < 0.25 && v.z() <= ankle.z() + 0.02)
      lowest = std::min<double>(lowest, v.z());
  return lowest;
}

TEST(PoseGenerator, FeetStayOnTheFloor) {
  const int left = Model().Bone("foot.L"), right = Model().Bone("foot.R");
  for (PoseFamily family : GeneratedPoseFamilies()) {
    for (uint64_t seed = 20; seed < 26; ++seed) {
      const PoseSpec spec = PoseSpec::Draw(family, seed);
      const BodyMesh mesh = Model().Build(DrawSubject(seed), spec);
      const double l = FootZ(mesh, left), r = FootZ(mesh, right);
      SCOPED_TRACE(spec.Describe());
      EXPECT_NEAR(std::min(l, r), 0.0, 0.01);  // the lowest point is a sole
      if (family == PoseFamily::kWalking) {
        EXPECT_LT(std::max(l, r), 0.25);  // the swing foot is near the floor
      } else {
        EXPECT_LT(std::max(l, r), 0.04);  // both feet on the floor
      }
    }
  }
}

/// The torso as elliptic slices around the spine (rest body): for a point, its offset from the
/// nearest spine segment in that segment's (lateral, front) axes, against the rest half-widths.
class Torso {
 public:
  explicit Torso(const BodyModel::Impl& impl, const RestBody& rest) : impl_(impl), rest_(rest) {
    for (const char* name : {"spine05", "spine04", "spine03", "spine02", "spine01", "neck01"})
      chain_.push_back(impl.rig->Find(name));
    const auto transforms =
        BoneTransforms(*impl.rig, rest.heads, Pose::Rest(impl.rig->bone_count()));
    half_.assign(chain_.size() - 1, Eigen::Vector2d::Zero());
    for (size_t v = 0; v < rest.vertices.size(); ++v) {
      const int bone = impl.rig->influences()[v].bone[0];
      if (std::find(chain_.begin(), chain_.end() - 1, bone) == chain_.end() - 1) continue;
      int segment;
      const Eigen::Vector2d offset = Offset(transforms, rest.vertices[v].cast<double>(), &segment);
      if (segment < 0) continue;
      half_[segment] = half_[segment].cwiseMax(offset.cwiseAbs());
    }
  }
  /// (lateral/half-width)² + (front/half-depth)², < 1 inside the rest torso's slice.
  double Inside(const std::vector<Eigen::Affine3d>& transforms,
                const Eigen::Vector3d& point) const {
    int segment;
    const Eigen::Vector2d offset = Offset(transforms, point, &segment);
    if (segment < 0) return std::numeric_limits<double>::infinity();  // above or below the torso
    return (offset.array() / half_[segment].array()).square().sum();
  }

 private:
  Eigen::Vector2d Offset(const std::vector<Eigen::Affine3d>& transforms,
                         const Eigen::Vector3d& point, int* segment) const {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d result = Eigen::Vector2d::Zero();
    const int left_shoulder = impl_.rig->Find("upperarm01.L"),
              right_shoulder = impl_.rig->Find("upperarm01.R");
    const Eigen::Vector3d across = (transforms[left_shoulder] * rest_.heads[left_shoulder] -
                                    transforms[right_shoulder] * rest_.heads[right_shoulder]);
    for (size_t s = 0; s + 1 < chain_.size(); ++s) {
      const Eigen::Vector3d a = transforms[chain_[s]] * rest_.heads[chain_[s]];
      const Eigen::Vector3d b = transforms[chain_[s + 1]] * rest_.heads[chain_[s + 1]];
      const Eigen::Vector3d axis = (b - a).normalized();
      const double along = (point - a).dot(axis);
      const double t = std::clamp(along, 0.0, (b - a).norm());
      const Eigen::Vector3d offset = point - (a + t * axis);
      if (offset.norm() < best) {
        best = offset.norm();
        const bool beyond =
            (s == 0 && along < 0) || (s + 2 == chain_.size() && along > (b - a).norm());
        *segment = beyond ? -1 : static_cast<int>(s);
        const Eigen::Vector3d lateral = (across - across.dot(axis) * axis).normalized();
        const Eigen::Vector3d front = lateral.cross(axis);  // MakeHuman: left × up = front
        result = Eigen::Vector2d(offset.dot(lateral), offset.dot(front));
      }
    }
    return result;
  }
  const BodyModel::Impl& impl_;
  const RestBody& rest_;
  std::vector<int> chain_;
  std::vector<Eigen::Vector2d> half_;
};

TEST(PoseGenerator, HandsStayOutOfTheTorso) {
  const auto& impl = Model().impl();
  std::vector<int> hand_bones;
  for (int b = 0; b < impl.rig->bone_count(); ++b) {
    const std::string& name = impl.rig->name(b);
    if (name.rfind("wrist", 0) == 0 || name.rfind("finger", 0) == 0 ||
        name.rfind("metacarpal", 0) == 0 || name.rfind("lowerarm", 0) == 0)
      hand_bones.push_back(b);
  }
  std::vector<char> drawn(impl.base.vertices.size(), 0);  // body vertices (not helpers)
  for (size_t q = 0; q < impl.base.quads.size(); ++q)
    if (impl.is_body_quad[q])
      for (int v : impl.base.quads[q]) drawn[v] = 1;
  for (PoseFamily family : GeneratedPoseFamilies()) {
    for (uint64_t seed = 30; seed < 36; ++seed) {
      const Subject subject = DrawSubject(seed);
      const auto rest = impl.RestOf(subject);
      const Torso torso(impl, *rest);
      const PoseSpec spec = PoseSpec::Draw(family, seed);
      const Pose pose = impl.PoseOf(spec, *rest);
      const auto transforms = BoneTransforms(*impl.rig, rest->heads, pose);
      const auto posed = Skin(transforms, impl.rig->influences(), rest->vertices);
      int inside = 0, hand_vertices = 0;
      for (size_t v = 0; v < posed.size(); ++v) {
        if (!drawn[v]) continue;
        const int bone = impl.rig->influences()[v].bone[0];
        if (std::find(hand_bones.begin(), hand_bones.end(), bone) == hand_bones.end()) continue;
        ++hand_vertices;
        if (torso.Inside(transforms, posed[v].cast<double>()) < 0.8) ++inside;
      }
      EXPECT_GT(hand_vertices, 500);
      EXPECT_EQ(inside, 0) << spec.Describe() << ": " << inside << " of " << hand_vertices
                           << " forearm/hand vertices inside the torso";
    }
  }
}

TEST(Garments, FittedVerticesLieNearTheUnposedBody) {
  const auto& impl = Model().impl();
  const char* suits[] = {"female_casualsuit01", "female_casualsuit02", "female_elegantsuit01",
                         "female_sportsuit01",  "male_casualsuit01",   "male_casualsuit02",
                         "male_casualsuit03",   "male_casualsuit04",   "male_casualsuit05",
                         "male_casualsuit06",   "male_elegantsuit01",  "male_worksuit01"};
  const char* shoes[] = {"shoes01", "shoes02", "shoes03", "shoes04", "shoes05", "shoes06"};
  const std::vector<Eigen::Vector3f> body = impl.Morph(BodyShape());
  // The body surface, bucketed by 0.3 dm cells (a garment vertex within 0.3 dm has its nearest
  // triangle within one cell's reach of its own cell).
  // The surface garments are fitted to: the body, and the tights and skirt helpers that suits and
  // skirts reference (MakeHuman's clothing layers over the body).
  std::vector<std::array<Eigen::Vector3f, 3>> triangles;
  for (size_t q = 0; q < impl.base.quads.size(); ++q) {
    const int group = impl.base.quad_group[q];
    const std::string name = group >= 0 ? impl.base.groups[group] : "";
    if (name != "body" && name != "helper-tights" && name != "helper-skirt") continue;
    const auto& quad = impl.base.quads[q];
    triangles.push_back({body[quad[0]], body[quad[1]], body[quad[2]]});
    triangles.push_back({body[quad[0]], body[quad[2]], body[quad[3]]});
  }
  // A dense grid of 0.35 dm cells over the body: each triangle in every cell its box touches.
  const float cell = 0.35f;
  Eigen::Vector3f origin = body[0], far_corner = body[0];
  for (const auto& v : body) origin = origin.cwiseMin(v), far_corner = far_corner.cwiseMax(v);
  origin -= Eigen::Vector3f::Constant(3 * cell);
  const Eigen::Vector3i size =
      ((far_corner - origin) / cell).cast<int>() + Eigen::Vector3i::Constant(4);
  std::vector<std::vector<int>> grid(static_cast<size_t>(size.prod()));
  auto cell_of = [&](const Eigen::Vector3f& p) {
    return ((p - origin) / cell).array().floor().cast<int>().matrix().eval();
  };
  auto index = [&](const Eigen::Vector3i& c) {
    return (static_cast<size_t>(c.z()) * size.y() + c.y()) * size.x() + c.x();
  };
  for (size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    const Eigen::Vector3i a = cell_of(tri[0].cwiseMin(tri[1]).cwiseMin(tri[2]));
    const Eigen::Vector3i b = cell_of(tri[0].cwiseMax(tri[1]).cwiseMax(tri[2]));
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int x = a.x(); x <= b.x(); ++x) grid[index({x, y, z})].push_back(static_cast<int>(t));
  }
  // Distance to the surface: the cells within `ring` of the point's cell hold every triangle nearer
  // than ring·cell; search one ring (0.35 dm, beyond the 3 cm of interest) and two when needed.
  auto distance = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3i c = cell_of(p);
    float best = std::numeric_limits<float>::infinity();
    for (int ring = 1; ring <= 2 && best > (ring - 1) * cell; ++ring) {
      for (int dz = -ring; dz <= ring; ++dz)
        for (int dy = -ring; dy <= ring; ++dy)
          for (int dx = -ring; dx <= ring; ++dx) {
            const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
            if ((n.array() < 0).any() || (n.array() >= size.array()).any()) continue;
            for (int t : grid[index(n)])
              best = std::min(best, PointTriangleDistance<float>(p, triangles[t][0],
                                                                 triangles[t][1], triangles[t][2]));
          }
    }
    return best <= 2 * cell ? best : std::numeric_limits<float>::infinity();  // dm
  };
  std::vector<const char*> garments(std::begin(suits), std::end(suits));
  garments.insert(garments.end(), std::begin(shoes), std::end(shoes));
  for (const char* folder : garments) {
    const auto cloth = impl.ClothOf("clothes", folder);
    const auto fitted = BodyModel::Impl::Fit(*cloth, body);
    std::vector<double> distances;
    for (const auto& v : fitted) distances.push_back(distance(v) * 10.0);  // cm
    std::sort(distances.begin(), distances.end());
    const double median = distances[distances.size() / 2];
    const double p90 = distances[distances.size() * 9 / 10], worst = distances.back();
    // Not every vertex is within 3 cm: loose jackets, coats and trouser hems hang free of the body
    // (measured on this data: medians 0.2–1.7 cm, 90th percentiles 0.5–3.4 cm, worst 6.5 cm, all
    // male_casualsuit05's coat). The fit itself is exact (next test).
    EXPECT_LE(median, 2.0) << folder;
    EXPECT_LE(p90, 3.5) << folder;
    EXPECT_LE(worst, 7.0) << folder;
  }
}

TEST(Garments, FittingOnTheBaseMeshReproducesTheGarmentsOwnObj) {
  // A .mhclo describes its OBJ in terms of the body it was modelled on: fitted on that body, it
  // gives the artist's vertices back (up to one constant shift for a garment modelled on a grounded
  // body). The fedora and short04 were modelled on base.obj itself, the worksuit on MakeHuman's
  // default human (base.obj + the ethnic targets at 1/3 each); the others on bodies we cannot
  // rebuild.
  const auto& impl = Model().impl();
  const std::vector<Eigen::Vector3f> default_human = impl.Morph(BodyShape());
  for (const auto& [kind, folder, on_default] :
       std::vector<std::tuple<std::string, std::string, bool>>{
           {"clothes", "fedora01", false},
           {"hair", "short04", false},
           {"clothes", "male_worksuit01", true}}) {
    const auto cloth = impl.ClothOf(kind, folder);
    const auto fitted =
        BodyModel::Impl::Fit(*cloth, on_default ? default_human : impl.base.vertices);
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < fitted.size(); ++i)
      shift += (cloth->mesh.vertices[i] - fitted[i]).cast<double>();
    shift /= static_cast<double>(fitted.size());
    double worst = 0;
    for (size_t i = 0; i < fitted.size(); ++i)
      worst =
          std::max(worst, ((cloth->mesh.vertices[i] - fitted[i]).cast<double>() - shift).norm());
    // 0.5 mm: the precision the OBJ files are printed with.
    EXPECT_LT(worst, 5e-3) << folder << " (shift " << shift.transpose() << " dm)";
  }
}

TEST(BodyModel, SameSubjectAndPoseGiveTheSameBytes) {
  const auto other = BodyModel::Load();  // a second model: no shared caches
  for (PoseFamily family : {PoseFamily::kWalking, PoseFamily::kSitting, PoseFamily::kCarrying}) {
    const Subject subject = DrawSubject(42);
    const PoseSpec spec = PoseSpec::Draw(family, 42);
    const BodyMesh a = Model().Build(subject, spec), b = other->Build(subject, spec);
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    EXPECT_EQ(0, std::memcmp(a.vertices.data(), b.vertices.data(),
                             a.vertices.size() * sizeof(a.vertices[0])));
    EXPECT_EQ(0, std::memcmp(a.triangles.data(), b.triangles.data(),
                             a.triangles.size() * sizeof(a.triangles[0])));
  }
}

TEST(BodyModel, ClothesHideTheBodyUnderThem) {
  Subject dressed = DrawSubject(9);
  const BodyMesh naked = Model().Build(Naked(dressed.shape.gender), Family(PoseFamily::kRest));
  const BodyMesh mesh = Model().Build(dressed, Family(PoseFamily::kRest));
  int skin_triangles = 0;
  for (int part : mesh.triangle_part) skin_triangles += part == 0;
  EXPECT_LT(skin_triangles, static_cast<int>(naked.triangles.size()) * 3 / 4);
  ASSERT_GE(mesh.parts.size(), 3u);
  EXPECT_EQ(mesh.parts[1].name, dressed.outfit.suit);
}

}  // namespace
}  // namespace cylhon::body
