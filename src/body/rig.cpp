#include "body/rig.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.h"

namespace cylhon::body {
namespace {

std::string LooseName(std::string name) {
  for (char& c : name) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (c == ' ' || c == '-') c = '_';
  }
  return name;
}

Eigen::Vector3d Mean(const std::vector<Eigen::Vector3f>& mesh, const std::vector<int>& vertices) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v : vertices) sum += mesh[v].cast<double>();
  return sum / static_cast<double>(vertices.size());
}

Eigen::Matrix3d AxisRotation(char axis, double degrees) {
  const double radians = degrees * M_PI / 180.0;
  const Eigen::Vector3d unit = axis == 'X'   ? Eigen::Vector3d::UnitX()
                               : axis == 'Y' ? Eigen::Vector3d::UnitY()
                                             : Eigen::Vector3d::UnitZ();
  return Eigen::AngleAxisd(radians, unit).toRotationMatrix();
}

}  // namespace

Influences TopSix(WeightList weights) {
  weights.erase(std::remove_if(weights.begin(), weights.end(),
                               [](const auto& w) { return w.second <= 1e-4f; }),
                weights.end());
  Influences influences;
  if (weights.empty()) {
    influences.weight[0] = 1.0f;  // bone 0 is the root
    return influences;
  }
  std::stable_sort(weights.begin(), weights.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  const bool capped = weights.size() > 6;
  if (capped) weights.resize(6);
  float sum = 0;
  for (const auto& w : weights) sum += w.second;
  for (size_t i = 0; i < weights.size(); ++i) {
    influences.bone[i] = weights[i].first;
    influences.weight[i] = capped ? weights[i].second / sum : weights[i].second;
  }
  return influences;
}

Rig::Rig(SkeletonFile skeleton, const WeightsFile& weights, int vertex_count) {
  for (const auto& bone : skeleton.bones) {
    index_[bone.name] = static_cast<int>(names_.size());
    loose_index_[LooseName(bone.name)] = static_cast<int>(names_.size());
    names_.push_back(bone.name);
    parent_.push_back(bone.parent.empty() ? -1 : index_.at(bone.parent));
    head_vertices_.push_back(skeleton.joint_vertices.at(bone.head_joint));
    tail_vertices_.push_back(skeleton.joint_vertices.at(bone.tail_joint));
    for (const auto* list : {&head_vertices_.back(), &tail_vertices_.back()})
      for (int v : *list)
        if (v < 0 || v >= vertex_count)
          throw Error("skeleton: joint of bone " + bone.name + " names vertex " +
                      std::to_string(v) + " beyond the mesh's " + std::to_string(vertex_count));
  }
  CYLHON_CHECK(!names_.empty() && parent_[0] == -1);
  // Body weights: normalised per vertex (they are stored unnormalised), tiny ones dropped.
  std::vector<WeightList> raw(vertex_count);
  for (const auto& [bone, pairs] : weights) {
    const int b = Find(bone);
    if (b < 0) throw Error("weights: bone " + bone + " is not in the skeleton");
    for (const auto& [vertex, weight] : pairs) {
      if (vertex < 0 || vertex >= vertex_count)
        throw Error("weights: bone " + bone + " weights vertex " + std::to_string(vertex) +
                    " beyond the mesh's " + std::to_string(vertex_count));
      raw[vertex].emplace_back(b, weight);
    }
  }
  full_weights_.resize(vertex_count);
  influences_.resize(vertex_count);
  for (int v = 0; v < vertex_count; ++v) {
    float sum = 0;
    for (const auto& w : raw[v]) sum += w.second;
    for (const auto& w : raw[v])
      if (sum > 0 && w.second / sum > 1e-4f) full_weights_[v].emplace_back(w.first, w.second / sum);
    influences_[v] = TopSix(full_weights_[v]);
  }
}

int Rig::Find(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

int Rig::FindLoose(const std::string& name) const {
  const auto it = loose_index_.find(LooseName(name));
  return it == loose_index_.end() ? -1 : it->second;
}

void Rig::Joints(const std::vector<Eigen::Vector3f>& mesh, std::vector<Eigen::Vector3d>* heads,
                 std::vector<Eigen::Vector3d>* tails) const {
  heads->resize(names_.size());
  tails->resize(names_.size());
  for (size_t b = 0; b < names_.size(); ++b) {
    (*heads)[b] = Mean(mesh, head_vertices_[b]);
    (*tails)[b] = Mean(mesh, tail_vertices_[b]);
  }
}

std::vector<Influences> Rig::InfluencesOf(const WeightsFile& weights, int vertex_count) const {
  std::vector<WeightList> lists(vertex_count);
  for (const auto& [bone, pairs] : weights) {
    const int b = Find(bone);
    if (b < 0 && pairs.empty()) continue;  // shoes' files list two bones of an older rig, empty
    if (b < 0) throw Error("garment weights: bone " + bone + " is not in the skeleton");
    for (const auto& [vertex, weight] : pairs)
      if (vertex >= 0 && vertex < vertex_count) lists[vertex].emplace_back(b, weight);
  }
  std::vector<Influences> influences(vertex_count);
  for (int v = 0; v < vertex_count; ++v) {
    float sum = 0;
    for (const auto& w : lists[v]) sum += w.second;
    if (sum > 0)
      for (auto& w : lists[v]) w.second /= sum;
    influences[v] = TopSix(lists[v]);
  }
  return influences;
}

std::vector<Eigen::Affine3d> BoneTransforms(const Rig& rig,
                                            const std::vector<Eigen::Vector3d>& heads,
                                            const Pose& pose) {
  CYLHON_CHECK(static_cast<int>(pose.rotation.size()) == rig.bone_count());
  std::vector<Eigen::Affine3d> transforms(rig.bone_count());
  for (int b = 0; b < rig.bone_count(); ++b) {
    Eigen::Affine3d local = Eigen::Affine3d::Identity();
    const Eigen::Vector3d head = heads[b];
    local.linear() = pose.rotation[b];
    local.translation() = head - pose.rotation[b] * head;  // T(h)·R·T(−h)
    if (rig.parent(b) < 0) {
      local.translation() += pose.root_translation;
      transforms[b] = local;
    } else {
      transforms[b] = transforms[rig.parent(b)] * local;
    }
  }
  return transforms;
}

std::vector<Eigen::Vector3f> Skin(const std::vector<Eigen::Affine3d>& transforms,
                                  const std::vector<Influences>& influences,
                                  const std::vector<Eigen::Vector3f>& rest) {
  CYLHON_CHECK(influences.size() == rest.size());
  std::vector<Eigen::Matrix<float, 3, 4>> matrices(transforms.size());
  std::vector<bool> identity(transforms.size());
  for (size_t b = 0; b < transforms.size(); ++b) {
    matrices[b] = transforms[b].matrix().topRows<3>().cast<float>();
    identity[b] = transforms[b].matrix().isIdentity(0.0);
  }
  std::vector<Eigen::Vector3f> posed(rest.size());
  for (size_t v = 0; v < rest.size(); ++v) {
    const Influences& in = influences[v];
    bool all_identity = true;
    for (int k = 0; k < 6 && in.weight[k] > 0; ++k)
      all_identity = all_identity && identity[in.bone[k]];
    if (all_identity) {  // exactly the rest position (no rounding through the weighted sum)
      posed[v] = rest[v];
      continue;
    }
    const Eigen::Vector4f point(rest[v].x(), rest[v].y(), rest[v].z(), 1.0f);
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (int k = 0; k < 6 && in.weight[k] > 0; ++k)
      sum += in.weight[k] * (matrices[in.bone[k]] * point);
    posed[v] = sum;
  }
  return posed;
}

Pose PoseFromBvh(const Rig& rig, const BvhFile& bvh, const std::vector<Eigen::Vector3d>& heads,
                 const std::vector<Eigen::Vector3d>& tails, const std::string& path) {
  auto joint_named = [&](const std::string& name) {
    for (size_t j = 0; j < bvh.joints.size(); ++j)
      if (rig.FindLoose(bvh.joints[j].name) >= 0 &&
          rig.FindLoose(bvh.joints[j].name) == rig.FindLoose(name))
        return static_cast<int>(j);
    return -1;
  };
  const int thigh = joint_named("upperleg02.L");
  if (thigh < 0 || bvh.joints[thigh].children.empty())
    throw Error(path + ": no joint upperleg02.L with a child (needed for the axes and the scale)");
  const Eigen::Vector3d thigh_child = bvh.joints[bvh.joints[thigh].children[0]].offset;
  const int shin = joint_named("lowerleg02.L");
  const Eigen::Vector3d shin_child = shin >= 0 && !bvh.joints[shin].children.empty()
                                         ? bvh.joints[bvh.joints[shin].children[0]].offset
                                         : thigh_child;
  // Z-up files map (x, y, z) -> (x, z, −y): C = [[1,0,0],[0,0,1],[0,−1,0]]; rotations R -> C·R·Cᵀ.
  Eigen::Matrix3d to_mh = Eigen::Matrix3d::Identity();
  if (std::abs(shin_child.y()) <= std::abs(shin_child.z())) to_mh << 1, 0, 0, 0, 0, 1, 0, -1, 0;

  Pose pose = Pose::Rest(rig.bone_count());
  for (const auto& joint : bvh.joints) {
    const int bone = rig.FindLoose(joint.name);
    if (bone < 0) continue;  // MakeHuman drops joints it has no bone for (tpose's metatarsals)
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const std::string& channel = joint.channels[c];
      if (channel.size() != 9)
        throw Error(path + ": unknown channel " + channel + " of " + joint.name);
      const char axis = static_cast<char>(std::toupper(static_cast<unsigned char>(channel[0])));
      if (channel.substr(1) == "rotation") {
        rotation = rotation * AxisRotation(axis, joint.values[c]);  // R = R_c1·R_c2·R_c3
      } else if (channel.substr(1) == "position") {
        position[axis - 'X'] = joint.values[c];
      } else {
        throw Error(path + ": unknown channel " + channel + " of " + joint.name);
      }
    }
    pose.rotation[bone] = to_mh * rotation * to_mh.transpose();
    if (rig.parent(bone) < 0) {
      const int mh_thigh = rig.Find("upperleg02.L");
      const double mh_length = mh_thigh >= 0 ? (tails[mh_thigh] - heads[mh_thigh]).norm() : 1.0;
      const double scale = thigh_child.norm() > 0 ? mh_length / thigh_child.norm() : 1.0;
      pose.root_translation = scale * (to_mh * position);
    }
  }
  return pose;
}

}  // namespace cylhon::body
