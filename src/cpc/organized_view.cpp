#include "cpc/organized_view.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "cpc/stages.h"
#include "io/pcd.h"

namespace cylhon {

OrganizedView BackProjectDepth(const DepthImage& depth, const Intrinsics& intrinsics,
                               double min_depth_m, double max_depth_m) {
  if (depth.width != intrinsics.width || depth.height != intrinsics.height) {
    throw Error("depth image: " + std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                " does not match the calibration's " + std::to_string(intrinsics.width) + "x" +
                std::to_string(intrinsics.height));
  }
  CYLHON_CHECK(depth.depth_mm.size() == static_cast<size_t>(depth.width) * depth.height);
  OrganizedView view;
  view.width = depth.width;
  view.height = depth.height;
  view.points_in_camera.resize(depth.depth_mm.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // eq. 3: x = (u − cx) z / fx, y = (v − cy) z / fy, z = depth.
  const float inv_fx = static_cast<float>(1.0 / intrinsics.fx);
  const float inv_fy = static_cast<float>(1.0 / intrinsics.fy);
  const float cx = static_cast<float>(intrinsics.cx), cy = static_cast<float>(intrinsics.cy);
  for (int v = 0; v < depth.height; ++v) {
    const float ray_y = (v - cy) * inv_fy;
    for (int u = 0; u < depth.width; ++u) {
      const size_t index = static_cast<size_t>(v) * depth.width + u;
      const uint16_t raw = depth.depth_mm[index];
      const float z_m = raw * 0.001f;
      if (raw == 0 || z_m < min_depth_m || z_m > max_depth_m) {
        view.points_in_camera[index] = Eigen::Vector3f(nan, nan, nan);
        continue;
      }
      view.points_in_camera[index] = Eigen::Vector3f((u - cx) * inv_fx * z_m, ray_y * z_m, z_m);
    }
  }
  return view;
}

OrganizedView ReadPcdView(const std::string& path) {
  PcdReadOptions read_options;
  read_options.allow_all_nan = true;  // a Kinect that saw nothing is a valid (empty) view
  OrganizedCloud cloud = ReadOrganizedPcd(path, read_options);
  OrganizedView view;
  view.width = cloud.width;
  view.height = cloud.height;
  view.points_in_camera = std::move(cloud.points_in_camera);
  return view;
}

OrganizedView Subsample(const OrganizedView& view, int stride) {
  CYLHON_CHECK(stride >= 1);
  if (stride == 1) return view;
  OrganizedView out;
  out.width = view.width / stride;
  out.height = view.height / stride;
  out.points_in_camera.reserve(static_cast<size_t>(out.width) * out.height);
  for (int v = 0; v < out.height; ++v) {
    for (int u = 0; u < out.width; ++u) {
      out.points_in_camera.push_back(
          view.points_in_camera[static_cast<size_t>(v * stride) * view.width + u * stride]);
    }
  }
  return out;
}

void OrientedCloud::Append(const OrientedCloud& other) {
  points.insert(points.end(), other.points.begin(), other.points.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  kinect.insert(kinect.end(), other.kinect.begin(), other.kinect.end());
}

OrientedCloud OrientedCloud::Select(const std::vector<int>& indices) const {
  OrientedCloud out;
  out.points.reserve(indices.size());
  out.normals.reserve(indices.size());
  out.kinect.reserve(indices.size());
  for (int index : indices) {
    out.points.push_back(points[index]);
    out.normals.push_back(normals[index]);
    out.kinect.push_back(kinect[index]);
  }
  return out;
}

void TransformCloud(const Rigid3& b_from_a, OrientedCloud* cloud) {
  const Eigen::Matrix3f rotation = b_from_a.RotationMatrix().cast<float>();
  const Eigen::Vector3f translation = b_from_a.translation.cast<float>();
  for (size_t i = 0; i < cloud->size(); ++i) {
    cloud->points[i] = rotation * cloud->points[i] + translation;  // eq. 4
    cloud->normals[i] = rotation * cloud->normals[i];
  }
}

OrientedCloud VoxelDownsample(const OrientedCloud& cloud, double voxel_size_m,
                              std::vector<int>* voxel_of_point) {
  if (voxel_size_m <= 0 || cloud.size() == 0) {
    if (voxel_of_point) {
      voxel_of_point->resize(cloud.size());
      for (size_t i = 0; i < cloud.size(); ++i) (*voxel_of_point)[i] = static_cast<int>(i);
    }
    return cloud;
  }
  struct Accumulator {
    Eigen::Vector3d point_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero();
    int count = 0;
  };
  const double inv_size = 1.0 / voxel_size_m;
  // Key: 20 bits per axis (±5 km at 1 cm) plus the Kinect, so voxels never mix Kinects.
  auto key_of = [inv_size](const Eigen::Vector3f& point, int kinect) {
    auto cell = [inv_size](float x) {
      return static_cast<uint64_t>(static_cast<int64_t>(std::floor(x * inv_size)) + (1 << 19)) &
             0xFFFFF;
    };
    return (static_cast<uint64_t>(kinect) << 60) | (cell(point.x()) << 40) |
           (cell(point.y()) << 20) | cell(point.z());
  };
  // Open addressing with linear probing (std::unordered_map's node allocations cost more than the
  // rest of the fusion).
  size_t capacity = 16;
  while (capacity < 2 * cloud.size()) capacity *= 2;
  const uint64_t kEmpty = ~uint64_t{0};
  std::vector<uint64_t> table_keys(capacity, kEmpty);
  std::vector<int> table_slots(capacity, -1);
  std::vector<Accumulator> slots;
  std::vector<int8_t> slot_kinect;
  std::vector<int> slot_of_point(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const uint64_t key = key_of(cloud.points[i], cloud.kinect[i]);
    size_t bucket = (key * 0x9E3779B97F4A7C15ull) >> 20 & (capacity - 1);
    while (table_keys[bucket] != kEmpty && table_keys[bucket] != key) bucket = (bucket + 1) & (capacity - 1);
    if (table_keys[bucket] == kEmpty) {
      table_keys[bucket] = key;
      table_slots[bucket] = static_cast<int>(slots.size());
      slots.emplace_back();
      slot_kinect.push_back(cloud.kinect[i]);
    }
    slot_of_point[i] = table_slots[bucket];
    Accumulator& slot = slots[table_slots[bucket]];
    slot.point_sum += cloud.points[i].cast<double>();
    slot.normal_sum += cloud.normals[i].cast<double>();
    ++slot.count;
  }
  OrientedCloud out;
  out.points.reserve(slots.size());
  out.normals.reserve(slots.size());
  out.kinect.reserve(slots.size());
  std::vector<int> output_of_slot(slots.size(), -1);
  for (size_t s = 0; s < slots.size(); ++s) {
    const double norm = slots[s].normal_sum.norm();
    if (!(norm > 1e-6 * slots[s].count)) continue;  // opposite normals cancelled: no direction left
    output_of_slot[s] = static_cast<int>(out.points.size());
    out.points.push_back((slots[s].point_sum / slots[s].count).cast<float>());
    out.normals.push_back((slots[s].normal_sum / norm).cast<float>());
    out.kinect.push_back(slot_kinect[s]);
  }
  if (voxel_of_point) {
    voxel_of_point->resize(cloud.size());
    for (size_t i = 0; i < cloud.size(); ++i) (*voxel_of_point)[i] = output_of_slot[slot_of_point[i]];
  }
  return out;
}

}  // namespace cylhon
