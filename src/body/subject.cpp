// Subjects and pose parameters drawn from a seed: who the person is, what they wear, what they do.
#include <algorithm>
#include <array>
#include <cstdio>
#include <sstream>

#include "body/body.h"
#include "core/error.h"
#include "core/rng.h"

namespace cylhon::body {
namespace {

struct Named {
  const char* name;
  PoseFamily family;
};
constexpr Named kFamilies[] = {
    {"rest", PoseFamily::kRest},
    {"bvh", PoseFamily::kBvh},
    {"standing", PoseFamily::kStanding},
    {"walking", PoseFamily::kWalking},
    {"sitting", PoseFamily::kSitting},
    {"bending", PoseFamily::kBending},
    {"reaching", PoseFamily::kReachingUp},
    {"crouching", PoseFamily::kCrouching},
    {"arms_crossed", PoseFamily::kArmsCrossed},
    {"phone", PoseFamily::kPhone},
    {"carrying", PoseFamily::kCarrying},
    {"leaning", PoseFamily::kLeaning},
};

// The garments of the vendored data (folder names), by who wears them.
const std::vector<std::string> kFemaleSuits = {"female_casualsuit01", "female_casualsuit02",
                                               "female_elegantsuit01", "female_sportsuit01"};
const std::vector<std::string> kMaleSuits = {
    "male_casualsuit01", "male_casualsuit02", "male_casualsuit03",  "male_casualsuit04",
    "male_casualsuit05", "male_casualsuit06", "male_elegantsuit01", "male_worksuit01"};
const std::vector<std::string> kShoes = {"shoes01", "shoes02", "shoes03",
                                         "shoes04", "shoes05", "shoes06"};
const std::vector<std::string> kFemaleHair = {"afro01", "bob01",      "bob02",  "braid01",
                                              "long01", "ponytail01", "short02"};
const std::vector<std::string> kMaleHair = {"afro01", "short01", "short02", "short03", "short04"};

using Rgb = Eigen::Vector3f;
// Clothing colours people wear (sRGB 0..1); bottoms lean to the darker ones.
const std::vector<Rgb> kTops = {
    {0.08f, 0.08f, 0.09f}, {0.25f, 0.25f, 0.27f}, {0.50f, 0.50f, 0.50f}, {0.90f, 0.90f, 0.88f},
    {0.12f, 0.15f, 0.30f}, {0.55f, 0.68f, 0.82f}, {0.62f, 0.56f, 0.40f}, {0.50f, 0.10f, 0.12f},
    {0.75f, 0.15f, 0.15f}, {0.35f, 0.38f, 0.20f}, {0.20f, 0.45f, 0.30f}, {0.80f, 0.72f, 0.58f},
    {0.85f, 0.55f, 0.60f}, {0.85f, 0.75f, 0.30f}, {0.40f, 0.27f, 0.17f}};
const std::vector<Rgb> kBottoms = {
    {0.08f, 0.08f, 0.09f}, {0.25f, 0.25f, 0.27f}, {0.12f, 0.15f, 0.30f}, {0.25f, 0.35f, 0.55f},
    {0.62f, 0.56f, 0.40f}, {0.40f, 0.27f, 0.17f}, {0.50f, 0.50f, 0.50f}, {0.80f, 0.72f, 0.58f}};
const std::vector<Rgb> kShoeColours = {
    {0.06f, 0.05f, 0.05f}, {0.30f, 0.18f, 0.10f}, {0.85f, 0.85f, 0.85f}, {0.40f, 0.40f, 0.42f}};
const std::vector<Rgb> kHairColours = {{0.05f, 0.04f, 0.04f},
                                       {0.17f, 0.10f, 0.06f},
                                       {0.30f, 0.20f, 0.12f},
                                       {0.45f, 0.20f, 0.10f},
                                       {0.75f, 0.62f, 0.40f}};
const Rgb kGreyHair{0.62f, 0.61f, 0.60f};
// Skin: MakeHuman's litsphere blend colours per race (caucasian, african, asian).
const Rgb kSkinCaucasian{0.843f, 0.639f, 0.517f}, kSkinAfrican{0.207f, 0.113f, 0.066f},
    kSkinAsian{0.721f, 0.568f, 0.431f};

double Uniform(Rng& rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(rng);
}
template <typename T>
const T& Pick(Rng& rng, const std::vector<T>& items) {
  return items[std::uniform_int_distribution<size_t>(0, items.size() - 1)(rng)];
}
Rgb Jitter(Rng& rng, const Rgb& colour, double amount) {
  Rgb out = colour * static_cast<float>(Uniform(rng, 1 - amount, 1 + amount));
  return out.cwiseMax(0.0f).cwiseMin(1.0f);
}
std::string Format(const char* format, double a, double b = 0) {
  char text[96];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

}  // namespace

const char* PoseFamilyName(PoseFamily family) {
  for (const auto& named : kFamilies)
    if (named.family == family) return named.name;
  return "?";
}

PoseFamily ParsePoseFamily(const std::string& name) {
  std::string known;
  for (const auto& named : kFamilies) {
    if (name == named.name) return named.family;
    known += std::string(known.empty() ? "" : ", ") + named.name;
  }
  throw Error("unknown pose family '" + name + "' (known: " + known + ")");
}

std::vector<PoseFamily> GeneratedPoseFamilies() {
  std::vector<PoseFamily> families;
  for (const auto& named : kFamilies)
    if (named.family != PoseFamily::kRest && named.family != PoseFamily::kBvh)
      families.push_back(named.family);
  return families;
}

std::vector<std::string> BvhPoseNames() {
  return {"fight01",    "fight02",    "fight03",    "fight04",    "fly01",
          "fly02",      "gym01",      "run01",      "sit01",      "standing01",
          "standing02", "standing03", "standing04", "standing05", "standing06"};
}

PoseSpec PoseSpec::Draw(PoseFamily family, uint64_t seed) {
  Rng rng(seed);
  PoseSpec spec;
  spec.family = family;
  spec.side = Uniform(rng, 0, 1) < 0.5 ? 1 : -1;
  spec.head_yaw_deg = Uniform(rng, -25, 25);
  spec.amount = Uniform(rng, 0, 1);
  switch (family) {
    case PoseFamily::kBvh:
      spec.bvh = Pick(rng, BvhPoseNames());
      break;
    case PoseFamily::kStanding:
      spec.arm_spread_deg = Uniform(rng, 3, 18);
      spec.arm_swing_deg = Uniform(rng, -10, 15);
      spec.elbow_deg = Uniform(rng, 5, 35);
      break;
    case PoseFamily::kWalking:
      spec.phase = Uniform(rng, 0, 1);
      spec.stride_m = Uniform(rng, 0.5, 0.8);
      spec.head_yaw_deg *= 0.5;
      break;
    case PoseFamily::kSitting:
      spec.seat_height_m = Uniform(rng, 0.40, 0.50);
      break;
    case PoseFamily::kReachingUp:
      spec.side = static_cast<int>(std::uniform_int_distribution<int>(-1, 1)(rng));
      break;
    case PoseFamily::kCarrying:
      spec.box_size_m = Uniform(rng, 0.30, 0.45);
      break;
    default:
      break;
  }
  return spec;
}

std::string PoseSpec::Describe() const {
  std::string text = PoseFamilyName(family);
  switch (family) {
    case PoseFamily::kBvh:
      return text + " " + bvh;
    case PoseFamily::kStanding:
      return text + Format(" arms %.0f deg out %.0f deg forward", arm_spread_deg, arm_swing_deg);
    case PoseFamily::kWalking:
      return text + Format(" phase %.2f stride %.2f m", phase, stride_m);
    case PoseFamily::kSitting:
      return text + Format(" seat %.2f m", seat_height_m);
    case PoseFamily::kCarrying:
      return text + Format(" box %.2f m", box_size_m);
    case PoseFamily::kBending:
    case PoseFamily::kCrouching:
    case PoseFamily::kReachingUp:
    case PoseFamily::kLeaning:
      return text + Format(" amount %.2f", amount) +
             (side > 0   ? " left"
              : side < 0 ? " right"
                         : " both");
    case PoseFamily::kPhone:
    case PoseFamily::kArmsCrossed:
      return text + (side > 0 ? " left" : " right");
    default:
      return text;
  }
}

std::string SubjectId(const BodyShape& shape, const Outfit& outfit) {
  std::ostringstream text;
  text.precision(9);
  text << shape.gender << ' ' << shape.age << ' ' << shape.muscle << ' ' << shape.weight << ' '
       << shape.height << ' ' << shape.african << ' ' << shape.asian << ' ' << shape.caucasian
       << '|' << outfit.suit << '|' << outfit.shoes << '|' << outfit.hair << '|' << outfit.hat
       << '|' << outfit.thumb_colours;
  for (const Rgb* rgb : {&outfit.skin_rgb, &outfit.top_rgb, &outfit.bottom_rgb, &outfit.shoes_rgb,
                         &outfit.hair_rgb, &outfit.hat_rgb})
    text << ' ' << rgb->x() << ' ' << rgb->y() << ' ' << rgb->z();
  char id[24];
  std::snprintf(id, sizeof id, "mh-%016llx",
                static_cast<unsigned long long>(StableHash(text.str())));
  return id;
}

Subject DrawSubject(uint64_t seed, const SubjectRanges& ranges) {
  Rng rng(seed);
  Subject subject;
  BodyShape& shape = subject.shape;
  const bool female = Uniform(rng, 0, 1) < 0.5;
  shape.gender = female ? Uniform(rng, 0.0, 0.2) : Uniform(rng, 0.8, 1.0);
  shape.age = Uniform(rng, ranges.age_min, ranges.age_max);
  shape.muscle = Uniform(rng, ranges.slider_min, ranges.slider_max);
  shape.weight = Uniform(rng, ranges.slider_min, ranges.slider_max);
  shape.height = Uniform(rng, ranges.height_min, ranges.height_max);
  // Race mix: one dominant ancestry, some of the others.
  std::array<double, 3> race = {Uniform(rng, 0, 0.3), Uniform(rng, 0, 0.3), Uniform(rng, 0, 0.3)};
  race[std::uniform_int_distribution<int>(0, 2)(rng)] += Uniform(rng, 0.6, 1.0);
  const double sum = race[0] + race[1] + race[2];
  shape.african = race[0] / sum, shape.asian = race[1] / sum, shape.caucasian = race[2] / sum;

  Outfit& outfit = subject.outfit;
  outfit.skin_rgb = Jitter(rng,
                           static_cast<float>(shape.african) * kSkinAfrican +
                               static_cast<float>(shape.asian) * kSkinAsian +
                               static_cast<float>(shape.caucasian) * kSkinCaucasian,
                           0.08);
  outfit.suit = Pick(rng, female ? kFemaleSuits : kMaleSuits);
  outfit.shoes = Pick(rng, kShoes);
  const bool bald = !female && Uniform(rng, 0, 1) < 0.1;
  outfit.hair = bald ? "" : Pick(rng, female ? kFemaleHair : kMaleHair);
  outfit.hat = Uniform(rng, 0, 1) < ranges.hat_probability ? "fedora01" : "";
  outfit.thumb_colours = Uniform(rng, 0, 1) < 0.4;
  outfit.top_rgb = Jitter(rng, Pick(rng, kTops), 0.15);
  outfit.bottom_rgb = Jitter(rng, Pick(rng, kBottoms), 0.15);
  outfit.shoes_rgb = Pick(rng, kShoeColours);
  const bool grey = shape.AgeYears() > 55 && Uniform(rng, 0, 1) < 0.6;
  outfit.hair_rgb = Jitter(rng, grey ? kGreyHair : Pick(rng, kHairColours), 0.1);
  outfit.hat_rgb = Pick(rng, kTops);
  subject.id = SubjectId(shape, outfit);
  return subject;
}

std::string Subject::Description() const {
  const double g = shape.gender;
  std::string text = g < 0.35 ? "female" : g > 0.65 ? "male" : "androgynous";
  text += Format(" %.0f y, height %.2f", shape.AgeYears(), shape.height);
  text += Format(", weight %.2f, muscle %.2f", shape.weight, shape.muscle);
  text += ", " + (outfit.suit.empty() ? std::string("no clothes") : outfit.suit);
  if (!outfit.shoes.empty()) text += ", " + outfit.shoes;
  text += ", " + (outfit.hair.empty() ? std::string("no") : outfit.hair) + " hair";
  if (!outfit.hat.empty()) text += ", " + outfit.hat;
  return text;
}

}  // namespace cylhon::body
