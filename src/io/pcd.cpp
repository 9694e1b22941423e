// PCD writing is done by hand (a fixed header + packed binary records: deterministic bytes, no PCL
// template instantiation); reading goes through pcl::PCDReader so every PCD flavour PCL knows
// (ascii, binary, binary_compressed) is accepted.
#include "io/pcd.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/atomic_file.h"
#include "core/error.h"

namespace cylhon {

void WriteOrganizedPcd(const std::string& path, const OrganizedCloud& cloud) {
  if (cloud.width <= 0 || cloud.height <= 0) {
    throw Error(path + ": cannot write an empty cloud (" + std::to_string(cloud.width) + "x" +
                std::to_string(cloud.height) + ")");
  }
  if (cloud.points_in_camera.size() != cloud.size()) {
    throw Error(path + ": " + std::to_string(cloud.points_in_camera.size()) + " points for a " +
                std::to_string(cloud.width) + "x" + std::to_string(cloud.height) + " cloud");
  }
  if (!cloud.rgb.empty() && cloud.rgb.size() != cloud.size() * 3) {
    throw Error(path + ": " + std::to_string(cloud.rgb.size()) + " RGB bytes (expected " +
                std::to_string(cloud.size() * 3) + ")");
  }
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgba\n"
      "SIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " +
      std::to_string(cloud.width) + "\nHEIGHT " + std::to_string(cloud.height) +
      "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(cloud.size()) + "\nDATA binary\n";
  std::string data(cloud.size() * 16, '\0');
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points_in_camera[i];
    // A point is either fully finite or fully NaN (PCL's convention for organized clouds).
    const bool finite = p.allFinite();
    const float xyz[3] = {finite ? p.x() : nan, finite ? p.y() : nan, finite ? p.z() : nan};
    uint32_t rgba = 0xFF000000u;  // PCL packs rgba as a << 24 | r << 16 | g << 8 | b
    if (!cloud.rgb.empty()) {
      rgba |= uint32_t(cloud.rgb[3 * i]) << 16 | uint32_t(cloud.rgb[3 * i + 1]) << 8 |
              cloud.rgb[3 * i + 2];
    }
    std::memcpy(&data[16 * i], xyz, 12);
    std::memcpy(&data[16 * i + 12], &rgba, 4);
  }
  EnsureParentDirectory(path);
  AtomicOutput output(path);
  {
    std::ofstream out(output.temp_path(), std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write (" + output.temp_path() + ")");
    out.write(header.data(), std::streamsize(header.size()));
    out.write(data.data(), std::streamsize(data.size()));
    out.close();
    if (!out) throw Error(path + ": write failed (disk full?)");
  }
  output.Commit();
}

OrganizedCloud ReadOrganizedPcd(const std::string& path, const PcdReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(path + ": cannot open PCD file (missing)");
  if (std::filesystem::file_size(path, ec) == 0)
    throw Error(path + ": empty file (expected a PCD)");

  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header_only;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  int header_status = -1;
  try {  // PCL's header parser throws std::out_of_range etc. on some garbage
    header_status =
        reader.readHeader(path, header_only, origin, orientation, version, data_type, data_index);
  } catch (const std::exception& error) {
    throw Error(path + ": not a PCD file (PCL: " + std::string(error.what()) + ")");
  }
  if (header_status != 0) throw Error(path + ": not a PCD file (PCL cannot parse its header)");
  if (header_only.fields.empty()) throw Error(path + ": not a PCD file (no FIELDS in its header)");
  bool has_x = false, has_y = false, has_z = false, has_rgb = false;
  for (const pcl::PCLPointField& field : header_only.fields) {
    const bool is_float = field.datatype == pcl::PCLPointField::FLOAT32 && field.count == 1;
    has_x |= field.name == "x" && is_float;
    has_y |= field.name == "y" && is_float;
    has_z |= field.name == "z" && is_float;
    has_rgb |= (field.name == "rgb" || field.name == "rgba") && field.count == 1;
  }
  if (!has_x || !has_y || !has_z)
    throw Error(path + ": missing x/y/z fields (expected float32 x, y and z)");
  if (header_only.width == 0 || header_only.height == 0)
    throw Error(path + ": empty cloud (0 points)");
  if (options.require_organized && header_only.height == 1) {
    throw Error(path + ": unorganized cloud (height 1, width " + std::to_string(header_only.width) +
                "; expected an organized width x height cloud)");
  }

  pcl::PCLPointCloud2 blob;
  int read_status = -1;
  try {
    read_status = reader.read(path, blob);
  } catch (const std::exception& error) {
    throw Error(path + ": corrupt PCD data (PCL: " + std::string(error.what()) + ")");
  }
  if (read_status != 0) throw Error(path + ": corrupt PCD data (PCL cannot read it)");
  OrganizedCloud cloud;
  cloud.width = int(blob.width);
  cloud.height = int(blob.height);
  if (blob.width == 0 || blob.height == 0) throw Error(path + ": empty cloud (0 points)");
  // pcl::fromPCLPointCloud2 trusts the header: a malformed one made it read past the data (fuzz
  // finding). The data must hold height rows of row_step bytes, and x/y/z/rgb must lie in a point.
  if (blob.point_step == 0 || uint64_t(blob.row_step) < uint64_t(blob.width) * blob.point_step ||
      uint64_t(blob.data.size()) < uint64_t(blob.row_step) * blob.height) {
    throw Error(path + ": corrupt PCD data (" + std::to_string(blob.data.size()) + " bytes for " +
                std::to_string(blob.width) + "x" + std::to_string(blob.height) + " points of " +
                std::to_string(blob.point_step) + " bytes)");
  }
  for (const pcl::PCLPointField& field : blob.fields) {
    const bool used = field.name == "x" || field.name == "y" || field.name == "z" ||
                      field.name == "rgb" || field.name == "rgba";
    if (used && uint64_t(field.offset) + 4 > blob.point_step) {
      throw Error(path + ": corrupt PCD header (field " + field.name + " at byte " +
                  std::to_string(field.offset) + " of a " + std::to_string(blob.point_step) +
                  "-byte point)");
    }
  }
  cloud.points_in_camera.resize(cloud.size());
  size_t finite = 0;
  auto store = [&](size_t i, float x, float y, float z) {
    const Eigen::Vector3f p(x, y, z);
    const bool ok = p.allFinite();
    cloud.points_in_camera[i] =
        ok ? p : Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    finite += ok ? 1 : 0;
  };
  if (has_rgb) {
    pcl::PointCloud<pcl::PointXYZRGBA> points;
    pcl::fromPCLPointCloud2(blob, points);
    if (points.size() != cloud.size())
      throw Error(path + ": point count does not match width x height");
    cloud.rgb.resize(cloud.size() * 3);
    for (size_t i = 0; i < points.size(); ++i) {
      store(i, points[i].x, points[i].y, points[i].z);
      cloud.rgb[3 * i] = points[i].r;
      cloud.rgb[3 * i + 1] = points[i].g;
      cloud.rgb[3 * i + 2] = points[i].b;
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> points;
    pcl::fromPCLPointCloud2(blob, points);
    if (points.size() != cloud.size())
      throw Error(path + ": point count does not match width x height");
    for (size_t i = 0; i < points.size(); ++i) store(i, points[i].x, points[i].y, points[i].z);
  }
  if (finite == 0 && !options.allow_all_nan) {
    throw Error(path + ": no finite point (all " + std::to_string(cloud.size()) +
                " points are NaN)");
  }
  return cloud;
}

}  // namespace cylhon
