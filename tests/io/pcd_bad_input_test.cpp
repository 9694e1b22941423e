// ReadOrganizedPcd refuses bad files with a cylhon::Error naming the file: missing, garbage, empty,
// missing x/y/z fields, unorganized (height 1), NaN-only, truncated binary data, and every header
// rule of its own header check (which runs before pcl::PCDReader sees the file). Inputs made here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.h"
#include "io/pcd.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("cylhon_pcd_bad_input_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  static const struct Cleanup {  // removed when the test program exits
    fs::path path;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  } cleanup{dir};
  return (dir / name).string();
}

std::string WriteFile(const std::string& name, const std::string& bytes) {
  const std::string path = TempPath(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  return path;
}

std::string AsciiPcd(const std::string& fields, const std::string& types, int width, int height,
                     const std::string& rows) {
  std::string sizes, counts;
  for (size_t i = 0, n = 0; i <= fields.size(); ++i) {
    if (i == fields.size() || fields[i] == ' ') {
      sizes += (n++ ? " 4" : "4");
      counts += (n > 1 ? " 1" : "1");
    }
  }
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " +
         counts + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(width * height) + "\nDATA ascii\n" +
         rows;
}

void ExpectRefused(const std::string& path, const std::string& expect,
                   const PcdReadOptions& options = {}) {
  try {
    ReadOrganizedPcd(path, options);
    ADD_FAILURE() << "ReadOrganizedPcd accepted " << path;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(expect), std::string::npos)
        << "expected '" << expect << "' in: " << message;
  }
}

// A header-check refusal: one line naming the file, what is wrong and what was expected.
void ExpectHeaderRefused(const std::string& name, const std::string& bytes,
                         const std::string& expect) {
  const std::string path = WriteFile(name, bytes);
  for (const bool organized : {true, false}) {
    PcdReadOptions options;
    options.require_organized = organized;
    options.allow_all_nan = !organized;
    try {
      ReadOrganizedPcd(path, options);
      ADD_FAILURE() << "ReadOrganizedPcd accepted " << name;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(expect), std::string::npos)
          << name << ": expected '" << expect << "' in: " << message;
      EXPECT_NE(message.find("(expected "), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

// The 2 x 2 ascii cloud the header tests mangle one line of.
std::string ValidAscii() {
  return AsciiPcd("x y z", "F F F", 2, 2, "0 0 1\n1 0 1\n0 1 1\n1 1 1\n");
}

// `text` with its first `from` replaced by `to` (the test fails if `from` is absent).
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the test input";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A header for an x/y/z float cloud of width x height points.
std::string XyzHeader(const std::string& width, const std::string& height,
                      const std::string& points, const std::string& data) {
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + width +
         "\nHEIGHT " + height + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " + data +
         "\n";
}

// PCL's binary_compressed data: uint32 compressed size, uint32 raw size, then LZF, here literal
// runs only (a control byte n - 1, then n <= 32 raw bytes).
std::string LzfBlock(const std::string& raw) {
  std::string lzf;
  for (size_t at = 0; at < raw.size(); at += 32) {
    const std::string run = raw.substr(at, 32);
    lzf += char(run.size() - 1) + run;
  }
  uint32_t sizes[2] = {uint32_t(lzf.size()), uint32_t(raw.size())};
  return std::string(reinterpret_cast<const char*>(sizes), 8) + lzf;
}

// A 2 x 2 x/y/z cloud in PCL's binary_compressed layout (field by field: all x, all y, all z).
std::string CompressedXyz(const std::vector<float>& x, const std::vector<float>& y,
                          const std::vector<float>& z) {
  std::string raw;
  for (const std::vector<float>* values : {&x, &y, &z})
    raw.append(reinterpret_cast<const char*>(values->data()), values->size() * sizeof(float));
  return raw;
}

const std::string kCompressedHeader = XyzHeader("2", "2", "4", "binary_compressed");

TEST(PcdBadInput, AsciiHelperMakesAValidFile) {
  const std::string path = WriteFile(
      "valid.pcd", AsciiPcd("x y z", "F F F", 2, 2, "0 0 1\n1 0 1\n0 1 1\nnan nan nan\n"));
  const OrganizedCloud cloud = ReadOrganizedPcd(path);
  EXPECT_EQ(cloud.width, 2);
  EXPECT_EQ(cloud.height, 2);
  EXPECT_TRUE(cloud.rgb.empty());
  EXPECT_FLOAT_EQ(cloud.points_in_camera[1].x(), 1.0f);
  EXPECT_TRUE(std::isnan(cloud.points_in_camera[3].z()));
}

TEST(PcdBadInput, MissingFile) { ExpectRefused(TempPath("does_not_exist.pcd"), "missing"); }

TEST(PcdBadInput, Garbage) {
  ExpectRefused(WriteFile("garbage.pcd", "this is not a point cloud\n\x01\x02\x03 at all\n"),
                "not a PCD");
  std::string random_bytes;
  for (int i = 0; i < 2000; ++i) random_bytes.push_back(char((i * 7919 + 13) % 256));
  ExpectRefused(WriteFile("random.pcd", random_bytes), "");
}

TEST(PcdBadInput, EmptyFileAndEmptyCloud) {
  ExpectRefused(WriteFile("empty.pcd", ""), "empty");
  ExpectRefused(WriteFile("zero_points.pcd", AsciiPcd("x y z", "F F F", 0, 0, "")), "");
}

TEST(PcdBadInput, MissingXyzFields) {
  ExpectRefused(WriteFile("no_z.pcd", AsciiPcd("x y", "F F", 2, 2, "0 0\n1 0\n0 1\n1 1\n")),
                "missing x/y/z");
  ExpectRefused(WriteFile("intensity.pcd", AsciiPcd("intensity", "F", 2, 2, "1\n2\n3\n4\n")),
                "missing x/y/z");
}

TEST(PcdBadInput, UnorganizedWhenOrganizedRequired) {
  const std::string path =
      WriteFile("unorganized.pcd", AsciiPcd("x y z", "F F F", 3, 1, "0 0 1\n1 0 1\n0 1 1\n"));
  ExpectRefused(path, "unorganized");
  PcdReadOptions options;
  options.require_organized = false;
  EXPECT_EQ(ReadOrganizedPcd(path, options).width, 3);
}

TEST(PcdBadInput, NanOnly) {
  const std::string path = WriteFile(
      "nan_only.pcd",
      AsciiPcd("x y z", "F F F", 2, 2, "nan nan nan\nnan nan nan\nnan nan nan\nnan nan nan\n"));
  ExpectRefused(path, "NaN");
  PcdReadOptions options;
  options.allow_all_nan = true;
  EXPECT_EQ(ReadOrganizedPcd(path, options).size(), 4u);
}

TEST(PcdBadInput, TruncatedBinaryData) {
  OrganizedCloud cloud;
  cloud.width = 8;
  cloud.height = 6;
  cloud.points_in_camera.assign(48, Eigen::Vector3f(0.1f, 0.2f, 1.5f));
  const std::string good = TempPath("truncated_source.pcd");
  WriteOrganizedPcd(good, cloud);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ExpectRefused(WriteFile("truncated.pcd", bytes.substr(0, bytes.size() - 100)), "");
}

TEST(PcdBadInput, HeaderCheckAcceptsCrlfCommentsAndOptionalLines) {
  std::string crlf;
  for (const char c : "# a comment\n" + ValidAscii())
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(ReadOrganizedPcd(WriteFile("crlf.pcd", crlf)).size(), 4u);
  // VERSION and VIEWPOINT may be left out; empty lines and comments may go anywhere in the header.
  std::string minimal = Replaced(Replaced(ValidAscii(), "VERSION 0.7\n", ""),
                                 "VIEWPOINT 0 0 0 1 0 0 0\n", "\n# comment \xc3\xa9\n\n");
  EXPECT_EQ(ReadOrganizedPcd(WriteFile("minimal.pcd", minimal)).size(), 4u);
  // A header just under the length bound.
  const std::string long_comment = "#" + std::string(60000, 'c') + "\n";
  EXPECT_EQ(ReadOrganizedPcd(WriteFile("long_comment.pcd", long_comment + ValidAscii())).size(),
            4u);
}

TEST(PcdBadInput, HeaderCheckAcceptsBinaryCompressed) {
  const std::string data = CompressedXyz({0, 1, 0, 1}, {0, 0, 1, 1}, {1, 2, 3, 4});
  const OrganizedCloud cloud =
      ReadOrganizedPcd(WriteFile("compressed.pcd", kCompressedHeader + LzfBlock(data)));
  ASSERT_EQ(cloud.size(), 4u);
  EXPECT_FLOAT_EQ(cloud.points_in_camera[1].x(), 1.0f);
  EXPECT_FLOAT_EQ(cloud.points_in_camera[2].y(), 1.0f);
  EXPECT_FLOAT_EQ(cloud.points_in_camera[3].z(), 4.0f);
}

TEST(PcdBadInput, HeaderValueCountsMustMatchFields) {
  ExpectHeaderRefused("size_count.pcd", Replaced(ValidAscii(), "SIZE 4 4 4", "SIZE 4 4"),
                      "SIZE has 2 values for 3 FIELDS");
  ExpectHeaderRefused("type_count.pcd", Replaced(ValidAscii(), "TYPE F F F", "TYPE F F F F"),
                      "TYPE has 4 values for 3 FIELDS");
  ExpectHeaderRefused("count_count.pcd", Replaced(ValidAscii(), "COUNT 1 1 1", "COUNT 1"),
                      "COUNT has 1 values for 3 FIELDS");
  ExpectHeaderRefused("no_fields.pcd", Replaced(ValidAscii(), "FIELDS x y z", "FIELDS"),
                      "FIELDS names no field");
}

TEST(PcdBadInput, HeaderSizesAndTypes) {
  for (const std::string size : {"3", "0", "16", "-4", "4.0", "H"}) {
    ExpectHeaderRefused("size_" + size + ".pcd",
                        Replaced(ValidAscii(), "SIZE 4 4 4", "SIZE 4 " + size + " 4"),
                        "is not a field size");
  }
  for (const std::string type : {"X", "f", "FF", "B"}) {
    ExpectHeaderRefused("type_" + type + ".pcd",
                        Replaced(ValidAscii(), "TYPE F F F", "TYPE F " + type + " F"),
                        "is not a field type");
  }
  // F needs 4 or 8 bytes; I and U take 1, 2, 4 or 8.
  for (const std::string size : {"1", "2"}) {
    ExpectHeaderRefused("float_size_" + size + ".pcd",
                        Replaced(ValidAscii(), "SIZE 4 4 4", "SIZE 4 4 " + size),
                        "field 3 has TYPE F and SIZE " + size);
  }
  const std::string with_label =
      AsciiPcd("x y z label", "F F F U", 2, 2, "0 0 1 7\n1 0 1 7\n0 1 1 7\n1 1 1 7\n");
  for (const std::string size : {"1", "2", "8"}) {
    const std::string path = WriteFile("label_" + size + ".pcd",
                                       Replaced(with_label, "SIZE 4 4 4 4", "SIZE 4 4 4 " + size));
    EXPECT_EQ(ReadOrganizedPcd(path).size(), 4u) << "U with SIZE " << size;
  }
}

TEST(PcdBadInput, HeaderCountsArePositive) {
  for (const std::string count : {"0", "-1", "x", "1.5", "99999999999999999999"}) {
    ExpectHeaderRefused("count_" + count + ".pcd",
                        Replaced(ValidAscii(), "COUNT 1 1 1", "COUNT 1 " + count + " 1"), "COUNT");
  }
}

TEST(PcdBadInput, HeaderWidthHeightPoints) {
  ExpectHeaderRefused("points_mismatch.pcd", Replaced(ValidAscii(), "POINTS 4", "POINTS 5"),
                      "WIDTH x HEIGHT = 2 x 2 = 4 but POINTS 5");
  // 65536 x 65537 wraps to 65536 in PCL's 32-bit product: PCL itself would accept this header.
  ExpectHeaderRefused("wrapping_product.pcd",
                      Replaced(Replaced(Replaced(ValidAscii(), "WIDTH 2", "WIDTH 65536"),
                                        "HEIGHT 2", "HEIGHT 65537"),
                               "POINTS 4", "POINTS 65536"),
                      "POINTS = WIDTH x HEIGHT");
  for (const std::string width : {"-2", "2.0", "0x2", "+2", "2147483648", "99999999999999999999"}) {
    ExpectHeaderRefused("width_" + width + ".pcd",
                        Replaced(ValidAscii(), "WIDTH 2", "WIDTH " + width), "is not an integer");
  }
  ExpectHeaderRefused("height_zero.pcd", Replaced(ValidAscii(), "HEIGHT 2", "HEIGHT 0"),
                      "HEIGHT 0: an empty cloud");
  ExpectHeaderRefused("two_widths.pcd", Replaced(ValidAscii(), "WIDTH 2", "WIDTH 2 2"),
                      "WIDTH has 2 values");
  // In range one by one, but 200 million 12-byte points do not fit PCL's 32-bit sizes.
  ExpectHeaderRefused("too_much_data.pcd", XyzHeader("200000000", "1", "200000000", "binary"),
                      "bytes of point data");
  ExpectHeaderRefused("huge_point.pcd",
                      Replaced(ValidAscii(), "COUNT 1 1 1", "COUNT 1 1 2147483647"),
                      "bytes a point");
}

TEST(PcdBadInput, HeaderDataLine) {
  for (const std::string data : {"DATA binaryX", "DATA Ascii", "DATA", "DATA ascii binary"}) {
    ExpectHeaderRefused("data.pcd", Replaced(ValidAscii(), "DATA ascii", data), "DATA");
  }
  ExpectHeaderRefused("data_glued.pcd", Replaced(ValidAscii(), "DATA ascii", "DATAAbinary"),
                      "line starts with \"DATAAbinary\"");
  const std::string header_only = ValidAscii().substr(0, ValidAscii().find("DATA ascii") + 10);
  ExpectHeaderRefused("ends_on_data.pcd", header_only, "the file ends on its DATA line");
}

TEST(PcdBadInput, HeaderKeywordsOrderAndText) {
  ExpectHeaderRefused("no_type.pcd", Replaced(ValidAscii(), "TYPE F F F\n", ""),
                      "no TYPE line before COUNT");
  ExpectHeaderRefused("no_data.pcd", Replaced(ValidAscii(), "DATA ascii\n", ""),
                      "line starts with \"0\"");
  ExpectHeaderRefused("no_data_at_all.pcd", ValidAscii().substr(0, ValidAscii().find("DATA ascii")),
                      "ends without a DATA line");
  ExpectHeaderRefused("swapped.pcd",
                      Replaced(Replaced(ValidAscii(), "SIZE 4 4 4\n", ""), "TYPE F F F\n",
                               "TYPE F F F\nSIZE 4 4 4\n"),
                      "no SIZE line before TYPE");
  ExpectHeaderRefused("version_late.pcd",
                      Replaced(Replaced(ValidAscii(), "VERSION 0.7\n", ""), "SIZE 4 4 4\n",
                               "SIZE 4 4 4\nVERSION 0.7\n"),
                      "VERSION after SIZE");
  ExpectHeaderRefused("size_first.pcd", "SIZE 4 4 4\n" + ValidAscii(),
                      "no FIELDS line before SIZE");
  ExpectHeaderRefused("twice.pcd", Replaced(ValidAscii(), "WIDTH 2\n", "WIDTH 2\nWIDTH 2\n"),
                      "a second WIDTH line");
  ExpectHeaderRefused("unknown.pcd", Replaced(ValidAscii(), "WIDTH 2", "WIDTHS 2"),
                      "line starts with \"WIDTHS\"");
  ExpectHeaderRefused("columns.pcd", Replaced(ValidAscii(), "FIELDS", "COLUMNS"), "COLUMNS");
  ExpectHeaderRefused(
      "nul.pcd", Replaced(ValidAscii(), "SIZE 4 4 4", std::string("SIZE 4 \0 4", 10)), "byte 0x00");
  ExpectHeaderRefused("latin1.pcd", Replaced(ValidAscii(), "FIELDS x", "FIELDS \xe9"), "byte 0xe9");
  ExpectHeaderRefused("blank.pcd", Replaced(ValidAscii(), "WIDTH 2\n", "WIDTH 2\n  \t\n"),
                      "white space only");
  ExpectHeaderRefused("version.pcd", Replaced(ValidAscii(), "VERSION 0.7", "VERSION v7"),
                      "VERSION");
  ExpectHeaderRefused("viewpoint6.pcd",
                      Replaced(ValidAscii(), "VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 0 0 0 1 0 0"),
                      "VIEWPOINT has 6 values");
  ExpectHeaderRefused(
      "viewpoint_nan.pcd",
      Replaced(ValidAscii(), "VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 0 0 0 nan 0 0 0"),
      "is not a finite number");
}

TEST(PcdBadInput, HeaderLengthIsBounded) {
  const std::string huge_comment = "#" + std::string(70000, 'c') + "\n";
  ExpectHeaderRefused("long_header.pcd", huge_comment + ValidAscii(),
                      "PCD header longer than 65536");
  ExpectHeaderRefused("no_newline.pcd", std::string(80000, 'x'), "PCD header longer than 65536");
}

TEST(PcdBadInput, DataMustHoldThePointsTheHeaderDeclares) {
  // ascii: at least one character and one separator per value.
  ExpectHeaderRefused(
      "ascii_short.pcd",
      Replaced(Replaced(Replaced(ValidAscii(), "WIDTH 2", "WIDTH 1000"), "HEIGHT 2", "HEIGHT 1000"),
               "POINTS 4", "POINTS 1000000"),
      "ascii PCD data has 24 bytes for 1000000 points of 3 values");
  const std::string binary_header = XyzHeader("2", "2", "4", "binary");
  ExpectHeaderRefused("binary_short.pcd", binary_header + std::string(47, '\0'),
                      "binary PCD data has 47 bytes for 4 points of 12 bytes");
  const std::string data = CompressedXyz({0, 1, 0, 1}, {0, 0, 1, 1}, {1, 2, 3, 4});
  ExpectHeaderRefused("compressed_no_sizes.pcd", kCompressedHeader + "1234",
                      "shorter than its 8-byte size prefix");
  ExpectHeaderRefused("compressed_truncated.pcd", kCompressedHeader + LzfBlock(data).substr(0, 30),
                      "compressed bytes but has");
  ExpectHeaderRefused("compressed_wrong_size.pcd", kCompressedHeader + LzfBlock(data.substr(0, 36)),
                      "uncompresses to 36 bytes");
  // A 10-byte LZF block cannot expand to 1.2 MB: PCL would allocate it before finding out.
  std::string bomb_sizes(8, '\0');
  const uint32_t sizes[2] = {10, 1200000};
  std::memcpy(&bomb_sizes[0], sizes, 8);
  ExpectHeaderRefused("compressed_bomb.pcd",
                      Replaced(Replaced(Replaced(kCompressedHeader, "WIDTH 2", "WIDTH 1000"),
                                        "HEIGHT 2", "HEIGHT 100"),
                               "POINTS 4", "POINTS 100000") +
                          bomb_sizes + std::string(10, '\0'),
                      "10 compressed bytes cannot hold 1200000 bytes");
}

TEST(PcdBadInput, NoHeaderKeywordRightAfterData) {
  // PCL keeps parsing header lines after DATA while they are empty, comments or keywords.
  ExpectHeaderRefused("keyword_after_data.pcd",
                      Replaced(ValidAscii(), "DATA ascii\n", "DATA ascii\n\n# c\nPOINTS 9999\n"),
                      "data line 3 after DATA starts with \"POINTS\"");
  const std::string binary_header = XyzHeader("2", "2", "4", "binary");
  std::string binary_data = "\nSIZE 8 8 8\n";
  binary_data.resize(48, '\0');
  ExpectHeaderRefused("binary_keyword.pcd", binary_header + binary_data, "starts with \"SIZE\"");
}

}  // namespace
}  // namespace cylhon
