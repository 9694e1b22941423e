// Organized point clouds as PCD files (binary XYZRGBA, what PCL's Kinect tools write): one file per
// Kinect per frame in a recording (DESIGN §4.3). PCL stays inside pcd.cpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace cylhon {

/// \brief A width × height organized cloud in one camera's frame (row-major, like the depth image).
struct OrganizedCloud {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points_in_camera;  // metres; NaN where there is no depth
  std::vector<uint8_t> rgb;                       // width × height × 3 (R, G, B), or empty

  size_t size() const { return size_t(width) * size_t(height); }
};

/// \brief Writes `cloud` as a binary XYZRGBA PCD (PCL-readable; RGB 0 when the cloud has no
/// colour), atomically and with deterministic bytes. Throws cylhon::Error naming the file on
/// failure or when the cloud's arrays do not match width × height.
void WriteOrganizedPcd(const std::string& path, const OrganizedCloud& cloud);

/// \brief What ReadOrganizedPcd accepts.
struct PcdReadOptions {
  bool require_organized = true;  // refuse height 1 (an unorganized cloud)
  bool allow_all_nan = false;     // accept a cloud with no finite point
};

/// \brief Reads a PCD through pcl::PCDReader. Throws cylhon::Error("<path>: ...") for a missing
/// file, garbage / not a PCD, an empty cloud, missing x/y/z fields, an unorganized cloud when
/// organized is required, or a cloud with no finite point. rgb is filled when the file has an rgb
/// or rgba field.
OrganizedCloud ReadOrganizedPcd(const std::string& path,
                                const PcdReadOptions& options = PcdReadOptions());

}  // namespace cylhon
