#include "io/h5_util.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/integrity.h"

namespace cylhon::h5 {
namespace {

std::string Describe(const H5::Exception& error) { return error.getDetailMsg(); }

H5::DataSet OpenDataSet(const H5::Group& group, const std::string& path, const std::string& name) {
  if (!group.nameExists(name)) throw Error(path + ": dataset /" + name + " is missing");
  return group.openDataSet(name);
}

std::vector<hsize_t> Dims(const H5::DataSet& dataset) {
  const H5::DataSpace space = dataset.getSpace();
  std::vector<hsize_t> dims(space.getSimpleExtentNdims());
  space.getSimpleExtentDims(dims.data());
  return dims;
}

hsize_t Count(const std::vector<hsize_t>& dims) {
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  return count;
}

void CheckClass(const H5::DataSet& dataset, H5T_class_t expected, const std::string& path,
                const std::string& name, const char* expected_text) {
  if (dataset.getTypeClass() != expected) {
    throw Error(path + ": /" + name + " has the wrong type (expected " + expected_text + ")");
  }
}

}  // namespace

H5::DSetCreatPropList NoTimes() {
  H5::DSetCreatPropList properties;
  H5Pset_obj_track_times(properties.getId(), false);
  return properties;
}

H5::FileCreatPropList FileNoTimes() {
  H5::FileCreatPropList properties;
  H5Pset_obj_track_times(properties.getId(), false);
  return properties;
}

H5::H5File Create(const std::string& path) {
  H5::Exception::dontPrint();
  try {
    return H5::H5File(path, H5F_ACC_TRUNC, FileNoTimes());
  } catch (const H5::Exception& error) {
    throw Error(path + ": cannot create HDF5 file (" + Describe(error) + ")");
  }
}

void WriteFileAtomically(const std::string& path, const std::function<void(H5::H5File&)>& write) {
  H5::Exception::dontPrint();
  std::string image;
  try {
    H5::FileAccPropList access;
    H5Pset_fapl_core(access.getId(), 4 << 20, /*backing_store=*/false);  // in memory only
    H5::H5File file(path, H5F_ACC_TRUNC, FileNoTimes(), access);
    write(file);
    WriteAttributes(file, {{"integrity", IntegrityPlaceholder()}});
    file.flush(H5F_SCOPE_GLOBAL);
    const ssize_t size = H5Fget_file_image(file.getId(), nullptr, 0);
    if (size <= 0) throw Error(path + ": HDF5 could not produce the file image");
    image.resize(static_cast<size_t>(size));
    if (H5Fget_file_image(file.getId(), image.data(), image.size()) != size) {
      throw Error(path + ": HDF5 could not produce the file image");
    }
    file.close();
  } catch (const H5::Exception& error) {
    throw Error(path + ": HDF5 write failed (" + Describe(error) + ")");
  }
  SealIntegrity(&image);
  WriteBytesAtomically(path, image);
}

std::string CheckStoreIntegrity(const std::string& path, bool absent_ok) {
  const std::string problem = CheckFileIntegrity(path);
  if (problem.empty() || !absent_ok) return problem;
  // An older store, one made by another tool, or not a store at all has no "integrity" attribute (its
  // bytes may still hold a removed one's text): the reader's own checks and messages apply to it.
  const bool no_record = problem.rfind("no integrity record", 0) == 0;
  try {
    H5::Exception::dontPrint();
    if (!H5::H5File::isHdf5(path)) return no_record ? "" : problem;
    H5::H5File file(path, H5F_ACC_RDONLY);
    return file.attrExists("integrity") ? problem : "";
  } catch (const H5::Exception&) {
    return no_record ? "" : problem;
  }
}

H5::H5File Open(const std::string& path) {
  H5::Exception::dontPrint();
  try {
    if (!H5::H5File::isHdf5(path)) throw Error(path + ": not an HDF5 file (or missing)");
    return H5::H5File(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception& error) {
    throw Error(path + ": cannot open HDF5 file (" + Describe(error) + ")");
  }
}

void WriteFloat(H5::Group& group, const std::string& name, const std::vector<float>& values,
                const std::vector<hsize_t>& dims, bool compress) {
  CYLHON_CHECK(Count(dims) == values.size());
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DSetCreatPropList properties = NoTimes();
  if (compress && dims[0] > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::min<hsize_t>(dims[0], 256);
    properties.setChunk(static_cast<int>(chunk.size()), chunk.data());
    properties.setDeflate(4);
  }
  H5::DataSet dataset = group.createDataSet(name, H5::PredType::NATIVE_FLOAT, space, properties);
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_FLOAT);
}

void WriteInt8(H5::Group& group, const std::string& name, const std::vector<int8_t>& values) {
  const hsize_t dims[1] = {values.size()};
  H5::DataSpace space(1, dims);
  H5::DataSet dataset = group.createDataSet(name, H5::PredType::NATIVE_INT8, space, NoTimes());
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_INT8);
}

void WriteInt64(H5::Group& group, const std::string& name, const std::vector<int64_t>& values) {
  const hsize_t dims[1] = {values.size()};
  H5::DataSpace space(1, dims);
  H5::DataSet dataset = group.createDataSet(name, H5::PredType::NATIVE_INT64, space, NoTimes());
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_INT64);
}

void WriteStrings(H5::Group& group, const std::string& name, const std::vector<std::string>& values) {
  const hsize_t dims[1] = {values.size()};
  H5::DataSpace space(1, dims);
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  H5::DataSet dataset = group.createDataSet(name, type, space, NoTimes());
  std::vector<const char*> pointers;
  for (const auto& value : values) pointers.push_back(value.c_str());
  if (!values.empty()) dataset.write(pointers.data(), type);
}

void WriteAttributes(H5::Group& group, const StoreAttributes& attributes) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  for (const auto& [key, value] : attributes) {
    H5::Attribute attribute = group.createAttribute(key, type, H5::DataSpace(H5S_SCALAR));
    const char* text = value.c_str();
    attribute.write(type, &text);
  }
}

std::vector<float> ReadFloat(const H5::Group& group, const std::string& path, const std::string& name,
                             std::vector<hsize_t>* dims) {
  const H5::DataSet dataset = OpenDataSet(group, path, name);
  CheckClass(dataset, H5T_FLOAT, path, name, "float32");
  *dims = Dims(dataset);
  std::vector<float> values(Count(*dims));
  if (!values.empty()) dataset.read(values.data(), H5::PredType::NATIVE_FLOAT);
  return values;
}

std::vector<int8_t> ReadInt8(const H5::Group& group, const std::string& path, const std::string& name) {
  const H5::DataSet dataset = OpenDataSet(group, path, name);
  CheckClass(dataset, H5T_INTEGER, path, name, "int8");
  const auto dims = Dims(dataset);
  if (dims.size() != 1) throw Error(path + ": /" + name + " must be one-dimensional");
  std::vector<int8_t> values(dims[0]);
  if (!values.empty()) dataset.read(values.data(), H5::PredType::NATIVE_INT8);
  return values;
}

std::vector<int64_t> ReadInt64(const H5::Group& group, const std::string& path, const std::string& name) {
  const H5::DataSet dataset = OpenDataSet(group, path, name);
  CheckClass(dataset, H5T_INTEGER, path, name, "int64");
  const auto dims = Dims(dataset);
  if (dims.size() != 1) throw Error(path + ": /" + name + " must be one-dimensional");
  std::vector<int64_t> values(dims[0]);
  if (!values.empty()) dataset.read(values.data(), H5::PredType::NATIVE_INT64);
  return values;
}

std::vector<std::string> ReadStrings(const H5::Group& group, const std::string& path,
                                     const std::string& name) {
  const H5::DataSet dataset = OpenDataSet(group, path, name);
  CheckClass(dataset, H5T_STRING, path, name, "variable-length string");
  const auto dims = Dims(dataset);
  if (dims.size() != 1) throw Error(path + ": /" + name + " must be one-dimensional");
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  std::vector<char*> pointers(dims[0], nullptr);
  if (!pointers.empty()) dataset.read(pointers.data(), type);
  std::vector<std::string> values;
  for (char* pointer : pointers) values.emplace_back(pointer ? pointer : "");
  if (!pointers.empty()) {
    H5Dvlen_reclaim(type.getId(), dataset.getSpace().getId(), H5P_DEFAULT, pointers.data());
  }
  return values;
}

StoreAttributes ReadAttributes(const H5::Group& group) {
  StoreAttributes attributes;
  const int count = group.getNumAttrs();
  for (int i = 0; i < count; ++i) {
    H5::Attribute attribute = group.openAttribute(static_cast<unsigned>(i));
    // The integrity record belongs to the file's bytes, not to what the store holds.
    if (attribute.getTypeClass() != H5T_STRING || attribute.getName() == "integrity") continue;
    std::string value;
    attribute.read(attribute.getStrType(), value);
    attributes[attribute.getName()] = value;
  }
  return attributes;
}

void CheckRows(const std::string& path, const std::string& name, size_t rows, size_t expected) {
  if (rows != expected) {
    throw Error(path + ": /" + name + " has " + std::to_string(rows) + " rows, expected " +
                std::to_string(expected));
  }
}

}  // namespace cylhon::h5
