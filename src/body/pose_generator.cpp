#include "body/pose_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace cylhon::body {
namespace {

const Eigen::Vector3d kLeft = Eigen::Vector3d::UnitX();
const Eigen::Vector3d kUp = Eigen::Vector3d::UnitY();
const Eigen::Vector3d kFront = Eigen::Vector3d::UnitZ();

double Radians(double degrees) { return degrees * M_PI / 180.0; }

Eigen::Matrix3d Rotation(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::AngleAxisd(Radians(degrees), axis.normalized()).toRotationMatrix();
}

/// Builds a Pose bone by bone; every call sees the rotations already set on the bone's parents.
class PoseBuilder {
 public:
  PoseBuilder(const Rig& rig, const RestBody& rest)
      : rig_(rig), rest_(rest), pose_(Pose::Rest(rig.bone_count())) {}

  int Bone(const std::string& name) const {
    const int bone = rig_.Find(name);
    CYLHON_CHECK(bone >= 0);
    return bone;
  }
  static std::string Sided(const std::string& name, int side) {
    return name + (side > 0 ? ".L" : ".R");
  }

  /// Rotation of bone b in the posed world (product of the rotations from the root down).
  Eigen::Matrix3d Global(int bone) const {
    Eigen::Matrix3d global = Eigen::Matrix3d::Identity();
    std::vector<int> chain;
    for (int b = bone; b >= 0; b = rig_.parent(b)) chain.push_back(b);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) global = global * pose_.rotation[*it];
    return global;
  }
  Eigen::Matrix3d ParentGlobal(int bone) const {
    return rig_.parent(bone) < 0 ? Eigen::Matrix3d::Identity() : Global(rig_.parent(bone));
  }
  /// Posed head of a bone (forward kinematics of the joints only).
  Eigen::Vector3d PosedHead(int bone) const {
    const auto transforms = BoneTransforms(rig_, rest_.heads, pose_);
    return transforms[bone] * rest_.heads[bone];
  }
  Eigen::Vector3d RestDirection(int bone) const {
    return (rest_.tails[bone] - rest_.heads[bone]).normalized();
  }
  Eigen::Vector3d Direction(int bone) const { return Global(bone) * RestDirection(bone); }

  /// Turns bone b (and everything below it) about a posed-world axis through its head.
  void Turn(const std::string& name, const Eigen::Vector3d& axis, double degrees) {
    const int bone = Bone(name);
    const Eigen::Matrix3d parent = ParentGlobal(bone);
    pose_.rotation[bone] =
        parent.transpose() * Rotation(axis, degrees) * parent * pose_.rotation[bone];
  }
  /// Points bone b along a posed-world direction (minimal rotation from where it points now).
  void Aim(const std::string& name, const Eigen::Vector3d& direction) {
    const int bone = Bone(name);
    const Eigen::Vector3d from = Direction(bone);
    const Eigen::Matrix3d swing =
        Eigen::Quaterniond::FromTwoVectors(from, direction.normalized()).toRotationMatrix();
    const Eigen::Matrix3d parent = ParentGlobal(bone);
    pose_.rotation[bone] = parent.transpose() * swing * parent * pose_.rotation[bone];
  }

  // ---- limbs ----
  /// Upper arm hanging `spread` out to the side and `swing` forward (deg); elbow flexed forward.
  void Arm(int side, double spread, double swing, double elbow) {
    const double a = Radians(spread), w = Radians(swing);
    const Eigen::Vector3d upper(side * std::sin(a), -std::cos(a) * std::cos(w),
                                std::cos(a) * std::sin(w));
    Aim(Sided("upperarm01", side), upper);
    Elbow(side, elbow);
  }
  /// Elbow flexion: the forearm turns from the upper arm's direction towards `hinge` (the front).
  void Elbow(int side, double degrees, const Eigen::Vector3d& hinge = kFront) {
    const Eigen::Vector3d upper = Direction(Bone(Sided("upperarm01", side)));
    Eigen::Vector3d towards = hinge - hinge.dot(upper) * upper;
    if (towards.norm() < 0.2) towards = kUp - kUp.dot(upper) * upper;
    towards.normalize();
    const double e = Radians(degrees);
    Aim(Sided("lowerarm01", side), std::cos(e) * upper + std::sin(e) * towards);
  }
  /// Hip flexion (thigh forward), knee flexion (shin back), and the foot's pitch against the floor
  /// (0 flat; + heel up). Abduction moves the thigh out to the side.
  void Leg(int side, double hip, double knee, double foot_pitch, double abduction = 0) {
    Turn(Sided("upperleg01", side), kLeft, -hip);
    if (abduction != 0) Turn(Sided("upperleg01", side), kFront, -side * abduction);
    Turn(Sided("lowerleg01", side), kLeft, knee);
    // Foot: undo the leg's pitch so that it lies flat, then pitch it.
    Turn(Sided("foot", side), kLeft, hip - knee + foot_pitch);
  }
  /// Trunk bend forward (+) or back (−), spread over the lumbar and thoracic bones.
  void Bend(double degrees) {
    const double share[] = {0.45, 0.25, 0.15, 0.1, 0.05};
    const char* bones[] = {"spine05", "spine04", "spine03", "spine02", "spine01"};
    for (int i = 0; i < 5; ++i) Turn(bones[i], kLeft, share[i] * degrees);
  }
  /// Lateral trunk bend towards `side`.
  void BendSideways(int side, double degrees) {
    const char* bones[] = {"spine05", "spine04", "spine03", "spine02"};
    for (const char* bone : bones) Turn(bone, kFront, -side * degrees / 4);
  }
  /// Head turned left (+) or right (−), and nodded down (+).
  void TurnHead(double yaw, double nod = 0) {
    Turn("neck01", kUp, yaw * 0.4);
    Turn("head", kUp, yaw * 0.6);
    if (nod != 0) Turn("head", kLeft, nod);
  }

  Pose& pose() { return pose_; }
  const Rig& rig() const { return rig_; }

 private:
  const Rig& rig_;
  const RestBody& rest_;
  Pose pose_;
};

void Standing(PoseBuilder& b, const PoseSpec& s) {
  // Arm variety: each arm its own spread, swing and elbow (the other side mirrored with an offset).
  b.Arm(s.side, s.arm_spread_deg, s.arm_swing_deg, s.elbow_deg);
  b.Arm(-s.side, s.arm_spread_deg * 0.7 + 3, -s.arm_swing_deg * 0.5, s.elbow_deg * 0.6 + 5);
  // Weight on one leg: the other knee relaxed.
  b.Leg(-s.side, 3, 8, 4);
}

void Walking(PoseBuilder& b, const PoseSpec& s, double leg_length_dm) {
  // Hip flexion amplitude from the step length: step ≈ 2·L·sin(A).
  const double amplitude =
      std::asin(std::clamp(s.stride_m * 10.0 / (2.0 * leg_length_dm), 0.05, 0.6)) * 180.0 / M_PI;
  for (int side : {1, -1}) {
    const double phase =
        side > 0 ? s.phase : std::fmod(s.phase + 0.5, 1.0);  // left heel strike at 0
    const double c = std::cos(2 * M_PI * phase);
    const double hip = amplitude * c + 4;
    // Knee: a little flexion in stance (loading), up to ~45° in swing (the foot clears the floor by
    // centimetres, not decimetres).
    const double swing = phase >= 0.5 ? std::sin(2 * M_PI * (phase - 0.5)) : 0.0;
    const double stance = phase < 0.5 ? std::sin(2 * M_PI * phase) : 0.0;
    const double knee =
        5 + 10 * std::max(0.0, stance) + 40 * std::max(0.0, swing) * (amplitude / 22.0);
    // Heel rises at push-off (phase ≈ 0.4–0.6).
    const double push_off = std::exp(-std::pow((phase - 0.52) / 0.08, 2));
    b.Leg(side, hip, knee, 25 * push_off + 10 * std::max(0.0, swing));
    // The arm swings with the opposite leg.
    b.Arm(side, 6, -0.6 * amplitude * c, 15 + 10 * std::max(0.0, -c));
  }
  b.Bend(4);
}

void Sitting(PoseBuilder& b, double hip) {
  // Shins near vertical (feet a little forward), feet flat; trunk upright, hands on the thighs.
  for (int side : {1, -1}) b.Leg(side, hip, hip - 5, 0, 4);
  b.Bend(-4);
  for (int side : {1, -1}) b.Arm(side, 10, 12, 70);  // forearms along the thighs
}

void Bending(PoseBuilder& b, const PoseSpec& s) {
  const double bend = 40 + 50 * s.amount;
  const double knee = 10 + 30 * s.amount;
  for (int side : {1, -1}) b.Leg(side, knee * 0.5, knee, 0);
  b.Bend(bend);
  // Arms hang towards the floor (one reaching lower).
  for (int side : {1, -1}) {
    b.Aim(PoseBuilder::Sided("upperarm01", side),
          Eigen::Vector3d(side * 0.15, -1.0, side == s.side ? 0.35 : 0.15));
    b.Elbow(side, side == s.side ? 8 : 25);
  }
  b.TurnHead(s.head_yaw_deg, -20);
}

void ReachingUp(PoseBuilder& b, const PoseSpec& s) {
  const double elevation = Radians(130 + 40 * s.amount);
  for (int side : {1, -1}) {
    if (s.side != 0 && side != s.side) {
      b.Arm(side, 8, 0, 12);
      continue;
    }
    const Eigen::Vector3d up(side * 0.25, -std::cos(elevation), std::sin(elevation));
    b.Aim(PoseBuilder::Sided("upperarm01", side), up);
    b.Elbow(side, 10 + 15 * (1 - s.amount));
  }
  b.Bend(-5);
  b.TurnHead(s.head_yaw_deg, -15);
}

void Crouching(PoseBuilder& b, const PoseSpec& s) {
  const double hip = 85 + 35 * s.amount;
  const double knee = 100 + 45 * s.amount;
  for (int side : {1, -1}) b.Leg(side, hip, knee, 15 + 20 * s.amount, 8);
  b.Bend(20 + 15 * s.amount);
  for (int side : {1, -1}) b.Arm(side, 10, 45, 40);
}

void ArmsCrossed(PoseBuilder& b, const PoseSpec& s) {
  for (int side : {1, -1}) {
    const bool front = side == s.side;  // this forearm lies over the other one
    b.Aim(PoseBuilder::Sided("upperarm01", side),
          Eigen::Vector3d(side * 0.3, -1.0, front ? 0.55 : 0.45));
    b.Aim(PoseBuilder::Sided("lowerarm01", side),
          Eigen::Vector3d(-side * 0.85, front ? 0.3 : 0.2, front ? 0.75 : 0.55));
  }
  b.Leg(-s.side, 3, 6, 3);
}

void Phone(PoseBuilder& b, const PoseSpec& s) {
  // The elbow out and a little forward below the shoulder, the forearm folded up so the hand comes
  // to the ear (aiming the forearm straight at the ear twisted the hand into the neck).
  const int side = s.side;
  b.Aim(PoseBuilder::Sided("upperarm01", side), Eigen::Vector3d(side * 0.6, -0.6, 0.45));
  b.Elbow(side, 145, kUp - side * 0.5 * kLeft);
  b.Arm(-side, 8, 5, 15);
  b.TurnHead(s.head_yaw_deg, 5);
}

void Carrying(PoseBuilder& b, const PoseSpec& s) {
  for (int side : {1, -1}) {
    b.Aim(PoseBuilder::Sided("upperarm01", side), Eigen::Vector3d(side * 0.2, -1.0, 0.35));
    // Forearms forward, a little inwards, holding the box's sides.
    const double inward = std::clamp(0.35 - s.box_size_m * 0.6, -0.1, 0.3);
    b.Aim(PoseBuilder::Sided("lowerarm01", side), Eigen::Vector3d(-side * inward, 0.05, 1.0));
  }
  b.Bend(-6);  // leaning back against the load
}

void Leaning(PoseBuilder& b, const PoseSpec& s) {
  // Leaning sideways on furniture: the trunk bends towards the support, the arm on that side
  // reaches out and down to it, the other leg crosses in front.
  const int side = s.side;
  const double lean = 8 + 12 * s.amount;
  b.BendSideways(side, lean);
  b.Arm(side, 30 + 25 * s.amount, 5, 8);
  b.Arm(-side, 12 + lean, 10, 25);  // clear of the tilted trunk
  b.Leg(-side, 10, 12, 8, -8);
}

}  // namespace

double LowestY(const Rig& rig, const RestBody& rest, const Pose& pose,
               const std::vector<int>& bones, bool garments_too) {
  const auto transforms = BoneTransforms(rig, rest.heads, pose);
  double lowest = std::numeric_limits<double>::infinity();
  auto scan = [&](const std::vector<Eigen::Vector3f>& vertices,
                  const std::vector<Influences>& influences, const std::vector<char>* drawn) {
    for (size_t v = 0; v < vertices.size(); ++v) {
      if (drawn != nullptr && !(*drawn)[v])
        continue;  // helpers (the ground cube) never touch the seat
      const Influences& in = influences[v];
      if (std::find(bones.begin(), bones.end(), in.bone[0]) == bones.end()) continue;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int k = 0; k < 6 && in.weight[k] > 0; ++k)
        sum += in.weight[k] * (transforms[in.bone[k]] * vertices[v].cast<double>());
      lowest = std::min(lowest, sum.y());
    }
  };
  scan(rest.vertices, rig.influences(), &rest.body_vertex);
  if (garments_too)
    for (const auto& worn : rest.worn) scan(worn.vertices, worn.cloth->influences, nullptr);
  return lowest;
}

Pose GeneratePose(const PoseSpec& spec, const Rig& rig, const RestBody& rest) {
  PoseBuilder builder(rig, rest);
  const int thigh = builder.Bone("upperleg01.L");
  const int foot = builder.Bone("foot.L");
  const double leg_length_dm = (rest.heads[thigh] - rest.heads[foot]).norm();
  switch (spec.family) {
    case PoseFamily::kStanding:
      Standing(builder, spec);
      break;
    case PoseFamily::kWalking:
      Walking(builder, spec, leg_length_dm);
      break;
    case PoseFamily::kBending:
      Bending(builder, spec);
      break;
    case PoseFamily::kReachingUp:
      ReachingUp(builder, spec);
      break;
    case PoseFamily::kCrouching:
      Crouching(builder, spec);
      break;
    case PoseFamily::kArmsCrossed:
      ArmsCrossed(builder, spec);
      break;
    case PoseFamily::kPhone:
      Phone(builder, spec);
      break;
    case PoseFamily::kCarrying:
      Carrying(builder, spec);
      break;
    case PoseFamily::kLeaning:
      Leaning(builder, spec);
      break;
    case PoseFamily::kSitting: {
      // Hip flexion chosen so that the seat contact (the lowest point of the buttocks: pelvis and
      // upper thighs) lies seat_height_m above the soles: bisection, the drop grows as the thighs
      // tilt down.
      std::vector<int> seat_bones, sole_bones;
      for (const char* name : {"root", "pelvis.L", "pelvis.R", "upperleg01.L", "upperleg01.R"})
        seat_bones.push_back(builder.Bone(name));
      for (int b = 0; b < rig.bone_count(); ++b)
        if (rig.name(b).rfind("foot", 0) == 0 || rig.name(b).rfind("toe", 0) == 0)
          sole_bones.push_back(b);
      const double target_dm = spec.seat_height_m * 10.0;
      double low = 45, high = 115;  // hip flexion (deg): high = thighs tilted up, seat lower
      Pose pose;
      for (int iteration = 0; iteration < 24; ++iteration) {
        const double hip = 0.5 * (low + high);
        PoseBuilder trial(rig, rest);
        Sitting(trial, hip);
        const double drop = LowestY(rig, rest, trial.pose(), seat_bones, true) -
                            LowestY(rig, rest, trial.pose(), sole_bones, true);
        if (drop > target_dm)
          low = hip;
        else
          high = hip;
        pose = trial.pose();
      }
      builder.pose() = pose;
      break;
    }
    case PoseFamily::kRest:
    case PoseFamily::kBvh:
      CYLHON_CHECK(false && "GeneratePose: not a generated family");
  }
  if (spec.family != PoseFamily::kBending && spec.family != PoseFamily::kPhone &&
      spec.family != PoseFamily::kReachingUp && spec.head_yaw_deg != 0)
    builder.TurnHead(spec.head_yaw_deg);
  return builder.pose();
}

}  // namespace cylhon::body
