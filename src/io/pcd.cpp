// PCD writing is done by hand (a fixed header + packed binary records: deterministic bytes, no PCL
// template instantiation); reading goes through pcl::PCDReader so every PCD flavour PCL knows
// (ascii, binary, binary_compressed) is accepted, but only after our own header check: PCL's
// readHeader trusts what it reads (a SIZE value that is not a number leaves an uninitialised
// offset, a POINTS line allocates POINTS x point size up front, a mangled header made it write past
// its buffer and corrupt the heap: found by the pcd_header fuzz target).
#include "io/pcd.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"

namespace cylhon {
namespace {

constexpr size_t kMaxHeaderBytes = 65536;  // a PCD header is a few hundred bytes
constexpr int64_t kMaxInt = std::numeric_limits<int32_t>::max();  // PCL keeps sizes in 32 bits
constexpr int64_t kLzfMaxExpansion = 88;  // an LZF back reference: 3 code bytes for <= 264 bytes

// The header keywords in the order the PCD format (and PCL's parser) requires them.
enum Keyword {
  kVersion,
  kFields,
  kSize,
  kType,
  kCount,
  kWidth,
  kHeight,
  kViewpoint,
  kPoints,
  kData
};
constexpr std::array<const char*, 10> kKeywords = {
    "VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
constexpr std::array<bool, 10> kRequired = {false, true, true,  true, true,
                                            true,  true, false, true, true};
const char* const kKeywordList =
    "VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA";

/// \brief What a PCD header declares, once CheckPcdHeader accepted it.
struct PcdHeader {
  std::vector<int64_t> sizes, counts;  // per field
  int64_t points = 0;
  int64_t point_bytes = 0;       // sum of SIZE x COUNT
  int64_t values_per_point = 0;  // sum of COUNT
  std::string data;              // ascii, binary or binary_compressed
  uint64_t header_bytes = 0;     // offset of the first data byte (after the DATA line)
};

std::vector<std::string> SplitOnBlanks(const std::string& line) {
  std::vector<std::string> tokens;
  size_t start = line.find_first_not_of(" \t");
  while (start != std::string::npos) {
    const size_t end = line.find_first_of(" \t", start);
    tokens.push_back(line.substr(start, end == std::string::npos ? end : end - start));
    start = line.find_first_not_of(" \t", end);
  }
  return tokens;
}

// A decimal integer made of digits only (no sign, no exponent) that is at most kMaxInt.
bool ParseInt(const std::string& token, int64_t* value) {
  if (token.empty() || token.size() > 18) return false;
  *value = 0;
  for (const char c : token) {
    if (c < '0' || c > '9') return false;
    *value = *value * 10 + (c - '0');
  }
  return *value <= kMaxInt;
}

bool ParseFiniteFloat(const std::string& token, double* value) {
  char* end = nullptr;
  *value = std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size() && std::isfinite(*value);
}

[[noreturn]] void ThrowHeaderError(const std::string& path, int line_number,
                                   const std::string& what, const std::string& expected) {
  throw Error(path + ": PCD header line " + std::to_string(line_number) + ": " + what +
              " (expected " + expected + ")");
}

std::string Quoted(const std::string& text) {
  return "\"" + (text.size() > 24 ? text.substr(0, 24) + "..." : text) + "\"";
}

/// \brief Reads and checks the header of the PCD file `path` (file_size bytes) the way the PCD
/// format defines it, so that pcl::PCDReader only ever sees a well-formed one. Throws
/// cylhon::Error("<path>: ... (expected ...)") for the first problem.
PcdHeader CheckPcdHeader(const std::string& path, uint64_t file_size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open PCD file (permission denied?)");
  std::string text(std::min<uint64_t>(file_size, kMaxHeaderBytes + 1), '\0');
  in.read(&text[0], std::streamsize(text.size()));
  text.resize(size_t(in.gcount()));

  int line_number = 0;
  auto fail = [&](const std::string& what, const std::string& expected) {
    ThrowHeaderError(path, line_number, what, expected);
  };
  PcdHeader header;
  int previous = -1;  // the last keyword seen
  size_t fields = 0;
  int64_t width = 0, height = 0;
  size_t position = 0;
  while (header.data.empty()) {
    if (position >= text.size()) {
      throw Error(path + ": PCD header ends without a DATA line after " +
                  std::to_string(line_number) + " lines (expected " + kKeywordList + ")");
    }
    const size_t newline = text.find('\n', position);
    const bool terminated = newline != std::string::npos;
    if (text.size() > kMaxHeaderBytes && (!terminated || newline + 1 > kMaxHeaderBytes)) {
      throw Error(path + ": PCD header longer than " + std::to_string(kMaxHeaderBytes) +
                  " bytes (expected a DATA line within the first " +
                  std::to_string(kMaxHeaderBytes) + " bytes)");
    }
    std::string line = text.substr(position, terminated ? newline - position : std::string::npos);
    position = terminated ? newline + 1 : text.size();
    ++line_number;
    if (line.empty()) continue;  // PCL skips empty lines too
    if (line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos) {
      fail("a line of white space only, where PCL stops reading the header",
           "an empty line, a # comment or a header keyword");
    }
    const bool comment = line[first] == '#';
    for (const char c : line) {
      const unsigned char byte = static_cast<unsigned char>(c);
      if ((byte < 0x20 && c != '\t') || byte == 0x7f || (byte >= 0x80 && !comment)) {
        char hex[8];
        std::snprintf(hex, sizeof(hex), "0x%02x", byte);
        fail(std::string(line_number == 1 ? "not a PCD file: " : "") + "byte " + hex +
                 " in a header line",
             "text lines of printable ASCII");
      }
    }
    if (comment) continue;
    const std::vector<std::string> tokens = SplitOnBlanks(line);
    int keyword = 0;
    while (keyword < int(kKeywords.size()) && tokens[0] != kKeywords[keyword]) ++keyword;
    if (keyword == int(kKeywords.size())) {
      fail(std::string(previous < 0 ? "not a PCD file: " : "") + "line starts with " +
               Quoted(tokens[0]),
           std::string("a # comment or one of ") + kKeywordList);
    }
    if (keyword == previous) fail(std::string("a second ") + kKeywords[keyword] + " line", "one");
    if (keyword < previous) {
      fail(std::string(kKeywords[keyword]) + " after " + kKeywords[previous],
           std::string("the order ") + kKeywordList);
    }
    for (int missing = previous + 1; missing < keyword; ++missing) {
      if (kRequired[missing]) {
        fail(std::string("no ") + kKeywords[missing] + " line before " + kKeywords[keyword],
             std::string("every one of FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, POINTS, DATA"));
      }
    }
    previous = keyword;
    const std::vector<std::string> values(tokens.begin() + 1, tokens.end());
    const std::string name = kKeywords[keyword];
    auto expect_one_per_field = [&] {
      if (values.size() != fields) {
        fail(name + " has " + std::to_string(values.size()) + " values for " +
                 std::to_string(fields) + " FIELDS",
             "one value per field");
      }
    };
    auto positive = [&](const std::string& token, const std::string& what) {
      int64_t value = 0;
      if (!ParseInt(token, &value)) {
        fail(what + " " + Quoted(token) + " is not an integer up to " + std::to_string(kMaxInt),
             "a positive integer");
      }
      if (value == 0) fail(what + " 0: an empty cloud", "a positive integer");
      return value;
    };
    auto single = [&] {
      if (values.size() != 1) {
        fail(name + " has " + std::to_string(values.size()) + " values", "one");
      }
      return values[0];
    };
    switch (Keyword(keyword)) {
      case kVersion:
        if (single().find_first_not_of("0123456789.") != std::string::npos)
          fail("VERSION " + Quoted(values[0]), "a version number such as 0.7");
        break;
      case kFields:
        if (values.empty()) fail("FIELDS names no field", "x y z ...");
        fields = values.size();
        break;
      case kSize:
        expect_one_per_field();
        for (const std::string& value : values) {
          if (value != "1" && value != "2" && value != "4" && value != "8")
            fail("SIZE " + Quoted(value) + " is not a field size", "1, 2, 4 or 8 bytes");
          header.sizes.push_back(value[0] - '0');
        }
        break;
      case kType:
        expect_one_per_field();
        for (size_t i = 0; i < fields; ++i) {
          if (values[i] != "I" && values[i] != "U" && values[i] != "F")
            fail("TYPE " + Quoted(values[i]) + " is not a field type", "I, U or F");
          if (values[i] == "F" && header.sizes[i] != 4 && header.sizes[i] != 8) {
            fail("field " + std::to_string(i + 1) + " has TYPE F and SIZE " +
                     std::to_string(header.sizes[i]),
                 "SIZE 4 or 8 for TYPE F");
          }
        }
        break;
      case kCount:
        expect_one_per_field();
        for (size_t i = 0; i < fields; ++i) {
          header.counts.push_back(positive(values[i], "COUNT"));
          header.point_bytes += header.sizes[i] * header.counts[i];  // < 2^35 x 8 x fields
          header.values_per_point += header.counts[i];
        }
        if (header.point_bytes > kMaxInt) {
          fail("points of " + std::to_string(header.point_bytes) + " bytes",
               "at most " + std::to_string(kMaxInt) + " bytes a point");
        }
        break;
      case kWidth:
        width = positive(single(), "WIDTH");
        break;
      case kHeight:
        height = positive(single(), "HEIGHT");
        break;
      case kViewpoint: {
        double value = 0;
        if (values.size() != 7) {
          fail("VIEWPOINT has " + std::to_string(values.size()) + " values",
               "7: tx ty tz qw qx qy qz");
        }
        for (const std::string& token : values)
          if (!ParseFiniteFloat(token, &value))
            fail("VIEWPOINT value " + Quoted(token) + " is not a finite number", "7 numbers");
        break;
      }
      case kPoints:
        header.points = positive(single(), "POINTS");
        if (width * height != header.points) {  // both <= 2^31: no overflow
          fail("WIDTH x HEIGHT = " + std::to_string(width) + " x " + std::to_string(height) +
                   " = " + std::to_string(width * height) + " but POINTS " +
                   std::to_string(header.points),
               "POINTS = WIDTH x HEIGHT");
        }
        if (header.points * header.point_bytes > kMaxInt) {
          fail(std::to_string(header.points) + " points of " + std::to_string(header.point_bytes) +
                   " bytes",
               "at most " + std::to_string(kMaxInt) + " bytes of point data");
        }
        break;
      case kData:
        if (single() != "ascii" && values[0] != "binary" && values[0] != "binary_compressed")
          fail("DATA " + Quoted(values[0]), "ascii, binary or binary_compressed");
        if (!terminated) fail("the file ends on its DATA line", "the point data after it");
        header.data = values[0];
        break;
    }
  }
  header.header_bytes = position;

  // The data must be there: PCL allocates POINTS x point size bytes before it reads any.
  const uint64_t data_bytes = file_size - header.header_bytes;
  const int64_t point_data = header.points * header.point_bytes;
  auto short_data = [&](const std::string& what, const std::string& expected) {
    throw Error(path + ": " + header.data + " PCD data " + what + " (expected " + expected + ")");
  };
  if (header.data == "ascii") {
    // Each value takes at least one character and one separator (the last newline may be missing).
    const int64_t minimum = header.points * header.values_per_point * 2 - 1;
    if (data_bytes < uint64_t(minimum)) {
      short_data("has " + std::to_string(data_bytes) + " bytes for " +
                     std::to_string(header.points) + " points of " +
                     std::to_string(header.values_per_point) + " values",
                 "at least " + std::to_string(minimum) + " bytes");
    }
  } else if (header.data == "binary") {
    if (data_bytes < uint64_t(point_data)) {
      short_data("has " + std::to_string(data_bytes) + " bytes for " +
                     std::to_string(header.points) + " points of " +
                     std::to_string(header.point_bytes) + " bytes (truncated file?)",
                 std::to_string(point_data) + " bytes");
    }
  } else {
    // binary_compressed: uint32 compressed size, uint32 uncompressed size, then LZF bytes.
    uint32_t sizes[2] = {0, 0};
    if (data_bytes >= 8) {
      in.clear();
      in.seekg(std::streamoff(header.header_bytes));
      in.read(reinterpret_cast<char*>(sizes), 8);
    }
    if (data_bytes < 8 || !in)
      short_data("is shorter than its 8-byte size prefix", "8 bytes or more");
    if (sizes[0] > data_bytes - 8) {
      short_data("declares " + std::to_string(sizes[0]) + " compressed bytes but has " +
                     std::to_string(data_bytes - 8) + " (truncated file?)",
                 "the compressed size to fit in the file");
    }
    if (int64_t(sizes[1]) != point_data) {
      short_data("uncompresses to " + std::to_string(sizes[1]) + " bytes but the header declares " +
                     std::to_string(header.points) + " points of " +
                     std::to_string(header.point_bytes) + " bytes",
                 std::to_string(point_data) + " bytes");
    }
    if (point_data > kLzfMaxExpansion * int64_t(sizes[0])) {
      short_data(std::to_string(sizes[0]) + " compressed bytes cannot hold " +
                     std::to_string(point_data) + " bytes",
                 "at most " + std::to_string(kLzfMaxExpansion) + "x LZF expansion");
    }
  }

  // PCL keeps reading header lines after DATA while they are empty, comments or keywords: data
  // that starts with a keyword (say "POINTS 9999") would change the header it uses.
  in.clear();
  in.seekg(std::streamoff(header.header_bytes));
  std::string line;
  for (int data_line = 1; std::getline(in, line); ++data_line) {
    if (line.empty()) continue;
    const size_t first = line.find_first_not_of(" \t\n\v\f\r");
    if (first == std::string::npos) break;
    if (line[first] == '#') continue;
    for (const char* keyword : {"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH",
                                "HEIGHT", "VIEWPOINT", "POINTS", "DATA"}) {
      if (line.compare(first, std::strlen(keyword), keyword) == 0) {
        throw Error(path + ": data line " + std::to_string(data_line) + " after DATA starts with " +
                    Quoted(keyword) + ", which PCL reads as a header line (expected point data)");
      }
    }
    break;
  }
  return header;
}

}  // namespace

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
  // One checked write of header + data (a full disk is an error naming `path`, never a cut file).
  WriteBytesAtomically(path, header + std::string(data.data(), data.size()));
}

OrganizedCloud ReadOrganizedPcd(const std::string& path, const PcdReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(path + ": cannot open PCD file (missing)");
  if (std::filesystem::file_size(path, ec) == 0)
    throw Error(path + ": empty file (expected a PCD)");
  CheckPcdHeader(path, std::filesystem::file_size(path, ec));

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
