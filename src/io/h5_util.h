// Small helpers over the HDF5 C++ API shared by the stores (src/io/stores.cpp, the scores store).
// Include only from .cpp files: it pulls H5Cpp.h.
#pragma once

#include <H5Cpp.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "io/stores.h"

namespace cylhon::h5 {

/// \brief Creation properties that leave out modification times, so the same data gives the same bytes.
H5::DSetCreatPropList NoTimes();
H5::FileCreatPropList FileNoTimes();

/// \brief Creates a file for writing (truncating); errors name `path`.
H5::H5File Create(const std::string& path);
/// \brief Builds the file in memory (HDF5's core driver), seals an "integrity" root attribute with
/// its size and checksum (core/integrity.h) and writes the bytes with WriteBytesAtomically: every
/// disk write is then ours and checked (a full disk is "<path>: cannot write: no space left on
/// device", with nothing under `path`), and HDF5 never prints close errors of a half-written file
/// on stderr. `write` adds the datasets and attributes.
void WriteFileAtomically(const std::string& path, const std::function<void(H5::H5File&)>& write);
/// \brief "" when the file at `path` carries an integrity record matching its bytes, else what is
/// wrong. Files written before records existed have none: `absent_ok` accepts them.
std::string CheckStoreIntegrity(const std::string& path, bool absent_ok);

/// \brief Opens an existing HDF5 file read-only; errors name `path`.
H5::H5File Open(const std::string& path);

void WriteFloat(H5::Group& group, const std::string& name, const std::vector<float>& values,
                const std::vector<hsize_t>& dims, bool compress = false);
void WriteInt8(H5::Group& group, const std::string& name, const std::vector<int8_t>& values);
void WriteInt64(H5::Group& group, const std::string& name, const std::vector<int64_t>& values);
void WriteStrings(H5::Group& group, const std::string& name, const std::vector<std::string>& values);
void WriteAttributes(H5::Group& group, const StoreAttributes& attributes);

/// \brief Readers check the dataset exists, its type class and rank, and return dims in `dims`.
std::vector<float> ReadFloat(const H5::Group& group, const std::string& path, const std::string& name,
                             std::vector<hsize_t>* dims);
std::vector<int8_t> ReadInt8(const H5::Group& group, const std::string& path, const std::string& name);
std::vector<int64_t> ReadInt64(const H5::Group& group, const std::string& path, const std::string& name);
std::vector<std::string> ReadStrings(const H5::Group& group, const std::string& path,
                                     const std::string& name);
StoreAttributes ReadAttributes(const H5::Group& group);

/// \brief Throws cylhon::Error "<path>: /<name> has N rows, expected M" when sizes disagree.
void CheckRows(const std::string& path, const std::string& name, size_t rows, size_t expected);

}  // namespace cylhon::h5
