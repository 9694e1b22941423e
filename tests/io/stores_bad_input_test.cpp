// Stores that are truncated, of the wrong kind or shape are refused naming the file and the dataset.
#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/stores.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

std::string ReadError(const std::string& path) {
  try {
    ReadDescriptors(path);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

DescriptorSet Small() {
  DescriptorSet set;
  set.dimension = 4;
  set.descriptors.assign(8, 0.25f);
  set.label = {1, 0};
  set.subject = {"a", "b"};
  set.view = {-1, -1};
  set.hypothesis_deg = {0, 90};
  set.true_front = {0, 0};
  set.frontal_deg = {0, NAN};
  set.sample_id = {"s/0", "s/1"};
  set.candidate = {0, 1};
  return set;
}

TEST(StoresBadInput, MissingGarbageAndTruncatedFilesAreNamed) {
  testing::TempDir dir("stores_bad");
  EXPECT_NE(ReadError(dir.File("missing.h5")).find("missing.h5"), std::string::npos);
  std::ofstream(dir.File("garbage.h5")) << "this is not hdf5";
  EXPECT_NE(ReadError(dir.File("garbage.h5")).find("garbage.h5"), std::string::npos);
  WriteDescriptors(dir.File("good.h5"), Small());
  const auto size = std::filesystem::file_size(dir.File("good.h5"));
  for (const double fraction : {0.9, 0.5, 0.1}) {
    std::filesystem::copy_file(dir.File("good.h5"), dir.File("cut.h5"),
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::resize_file(dir.File("cut.h5"), static_cast<uintmax_t>(size * fraction));
    EXPECT_NE(ReadError(dir.File("cut.h5")).find("cut.h5"), std::string::npos) << fraction;
  }
}

TEST(StoresBadInput, AStoreEditedAfterItWasWrittenIsRefusedAsDamaged) {
  testing::TempDir dir("stores_edited");
  WriteDescriptors(dir.File("d.h5"), Small());
  {
    H5::H5File file(dir.File("d.h5"), H5F_ACC_RDWR);
    file.unlink("sample_id");
  }
  const std::string message = ReadError(dir.File("d.h5"));
  EXPECT_NE(message.find("d.h5: file truncated or corrupt (checksum mismatch"), std::string::npos)
      << message;
}

// The edits below also drop the integrity record (as a store made by another tool has none), so
// that the shape and attribute checks behind it are what refuses them.
TEST(StoresBadInput, WrongShapesAndMissingAttributesAreNamed) {
  testing::TempDir dir("stores_shapes");
  WriteDescriptors(dir.File("d.h5"), Small());
  {
    H5::H5File file(dir.File("d.h5"), H5F_ACC_RDWR);
    file.removeAttr("integrity");
    file.unlink("label");
    const hsize_t dims[1] = {3};
    file.createDataSet("label", H5::PredType::NATIVE_INT8, H5::DataSpace(1, dims));
  }
  std::string message = ReadError(dir.File("d.h5"));
  EXPECT_NE(message.find("/label has 3 rows, expected 2"), std::string::npos) << message;

  WriteDescriptors(dir.File("e.h5"), Small());
  {
    H5::H5File file(dir.File("e.h5"), H5F_ACC_RDWR);
    file.removeAttr("integrity");
    file.removeAttr("cylhon_store");
  }
  message = ReadError(dir.File("e.h5"));
  EXPECT_NE(message.find("not a cylhon store"), std::string::npos) << message;

  WriteDescriptors(dir.File("f.h5"), Small());
  {
    H5::H5File file(dir.File("f.h5"), H5F_ACC_RDWR);
    file.removeAttr("integrity");
    file.unlink("sample_id");
  }
  message = ReadError(dir.File("f.h5"));
  EXPECT_NE(message.find("/sample_id is missing"), std::string::npos) << message;
}

}  // namespace
}  // namespace cylhon
