#include "io/stores.h"

#include <cmath>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/version.h"
#include "io/h5_util.h"

namespace cylhon {
namespace {

// Attributes every store carries; the caller's attributes are kept and these are added.
StoreAttributes WithProvenance(StoreAttributes attributes, const std::string& kind) {
  attributes["cylhon_store"] = kind;
  attributes.emplace("git_commit", GitCommit());
  attributes.emplace("cylhon_version", Version());
  return attributes;
}

void CheckKind(const std::string& path, const StoreAttributes& attributes, const std::string& kind) {
  const auto it = attributes.find("cylhon_store");
  if (it == attributes.end()) throw Error(path + ": not a cylhon store (no cylhon_store attribute)");
  if (it->second != kind) {
    throw Error(path + ": is a " + it->second + " store, expected " + kind);
  }
}

template <typename Write>
void WriteAtomically(const std::string& path, Write write) {
  h5::WriteFileAtomically(path, [&](H5::H5File& file) { write(file); });
}

// Every read first checks the file's integrity record: a store cut short or bit-flipped is refused
// here, before HDF5 decodes anything of it.
template <typename Read>
auto ReadGuarded(const std::string& path, Read read) {
  if (!std::filesystem::is_regular_file(path))
    throw Error(path + ": not an HDF5 file (or missing)");
  const std::string problem = h5::CheckStoreIntegrity(path, /*absent_ok=*/true);
  if (!problem.empty()) throw Error(path + ": file truncated or corrupt (" + problem + ")");
  try {
    H5::H5File file = h5::Open(path);
    return read(file);
  } catch (const H5::Exception& error) {
    throw Error(path + ": HDF5 read failed, file truncated or corrupt (" + error.getDetailMsg() + ")");
  }
}

}  // namespace

void DescriptorSet::Append(const DescriptorSet& other) {
  if (other.rows() == 0) return;
  if (rows() == 0 && dimension == 0) dimension = other.dimension;
  CYLHON_CHECK(dimension == other.dimension);
  descriptors.insert(descriptors.end(), other.descriptors.begin(), other.descriptors.end());
  label.insert(label.end(), other.label.begin(), other.label.end());
  subject.insert(subject.end(), other.subject.begin(), other.subject.end());
  view.insert(view.end(), other.view.begin(), other.view.end());
  hypothesis_deg.insert(hypothesis_deg.end(), other.hypothesis_deg.begin(), other.hypothesis_deg.end());
  true_front.insert(true_front.end(), other.true_front.begin(), other.true_front.end());
  frontal_deg.insert(frontal_deg.end(), other.frontal_deg.begin(), other.frontal_deg.end());
  sample_id.insert(sample_id.end(), other.sample_id.begin(), other.sample_id.end());
  candidate.insert(candidate.end(), other.candidate.begin(), other.candidate.end());
}

void WriteCandidates(const std::string& path, const CandidateSet& set) {
  std::vector<float> points, normals, frontal_deg;
  std::vector<int64_t> offsets = {0};
  std::vector<int8_t> view, label;
  std::vector<std::string> sample_id, subject;
  for (const Candidate& candidate : set.candidates) {
    CYLHON_CHECK(candidate.points_in_world.size() == candidate.normals_in_world.size());
    for (size_t i = 0; i < candidate.points_in_world.size(); ++i) {
      for (int axis = 0; axis < 3; ++axis) {
        points.push_back(candidate.points_in_world[i][axis]);
        normals.push_back(candidate.normals_in_world[i][axis]);
      }
    }
    offsets.push_back(offsets.back() + static_cast<int64_t>(candidate.points_in_world.size()));
    view.push_back(static_cast<int8_t>(candidate.view));
    label.push_back(static_cast<int8_t>(candidate.label));
    sample_id.push_back(candidate.sample_id);
    subject.push_back(candidate.subject);
    frontal_deg.push_back(candidate.frontal_deg);
  }
  const hsize_t point_count = offsets.back();
  WriteAtomically(path, [&](H5::H5File& file) {
    h5::WriteFloat(file, "points", points, {point_count, 3}, true);
    h5::WriteFloat(file, "normals", normals, {point_count, 3}, true);
    h5::WriteInt64(file, "offsets", offsets);
    h5::WriteInt8(file, "view", view);
    h5::WriteInt8(file, "label", label);
    h5::WriteStrings(file, "sample_id", sample_id);
    h5::WriteStrings(file, "subject", subject);
    h5::WriteFloat(file, "frontal_deg", frontal_deg, {frontal_deg.size()});
    h5::WriteAttributes(file, WithProvenance(set.attributes, "candidates"));
  });
}

CandidateSet ReadCandidates(const std::string& path) {
  return ReadGuarded(path, [&](H5::H5File& file) {
    CandidateSet set;
    set.attributes = h5::ReadAttributes(file);
    CheckKind(path, set.attributes, "candidates");
    std::vector<hsize_t> point_dims, normal_dims, frontal_dims;
    const auto points = h5::ReadFloat(file, path, "points", &point_dims);
    const auto normals = h5::ReadFloat(file, path, "normals", &normal_dims);
    if (point_dims.size() != 2 || point_dims[1] != 3) throw Error(path + ": /points must be [M,3]");
    if (normal_dims != point_dims) throw Error(path + ": /normals must have the shape of /points");
    const auto offsets = h5::ReadInt64(file, path, "offsets");
    if (offsets.empty() || offsets.front() != 0 || offsets.back() != static_cast<int64_t>(point_dims[0])) {
      throw Error(path + ": /offsets must start at 0 and end at the number of points");
    }
    const size_t count = offsets.size() - 1;
    const auto view = h5::ReadInt8(file, path, "view");
    const auto label = h5::ReadInt8(file, path, "label");
    const auto sample_id = h5::ReadStrings(file, path, "sample_id");
    const auto subject = h5::ReadStrings(file, path, "subject");
    const auto frontal_deg = h5::ReadFloat(file, path, "frontal_deg", &frontal_dims);
    h5::CheckRows(path, "view", view.size(), count);
    h5::CheckRows(path, "label", label.size(), count);
    h5::CheckRows(path, "sample_id", sample_id.size(), count);
    h5::CheckRows(path, "subject", subject.size(), count);
    h5::CheckRows(path, "frontal_deg", frontal_deg.size(), count);
    for (size_t k = 0; k < count; ++k) {
      if (offsets[k + 1] < offsets[k]) throw Error(path + ": /offsets must not decrease");
      Candidate candidate;
      for (int64_t i = offsets[k]; i < offsets[k + 1]; ++i) {
        candidate.points_in_world.emplace_back(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
        candidate.normals_in_world.emplace_back(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
      }
      candidate.view = view[k];
      candidate.label = label[k];
      candidate.sample_id = sample_id[k];
      candidate.subject = subject[k];
      candidate.frontal_deg = frontal_deg[k];
      set.candidates.push_back(std::move(candidate));
    }
    return set;
  });
}

void WriteDescriptors(const std::string& path, const DescriptorSet& set) {
  const size_t rows = set.rows();
  CYLHON_CHECK(set.descriptors.size() == rows * static_cast<size_t>(set.dimension));
  CYLHON_CHECK(set.subject.size() == rows && set.view.size() == rows && set.hypothesis_deg.size() == rows &&
               set.true_front.size() == rows && set.frontal_deg.size() == rows &&
               set.sample_id.size() == rows && set.candidate.size() == rows);
  StoreAttributes attributes = WithProvenance(set.attributes, "descriptors");
  attributes["dimension"] = std::to_string(set.dimension);
  WriteAtomically(path, [&](H5::H5File& file) {
    h5::WriteFloat(file, "descriptors", set.descriptors,
                   {static_cast<hsize_t>(rows), static_cast<hsize_t>(set.dimension)}, true);
    h5::WriteInt8(file, "label", set.label);
    h5::WriteStrings(file, "subject", set.subject);
    h5::WriteInt8(file, "view", set.view);
    h5::WriteFloat(file, "hypothesis_deg", set.hypothesis_deg, {rows});
    h5::WriteInt8(file, "true_front", set.true_front);
    h5::WriteFloat(file, "frontal_deg", set.frontal_deg, {rows});
    h5::WriteStrings(file, "sample_id", set.sample_id);
    h5::WriteInt64(file, "candidate", set.candidate);
    h5::WriteAttributes(file, attributes);
  });
}

DescriptorSet ReadDescriptors(const std::string& path) {
  return ReadGuarded(path, [&](H5::H5File& file) {
    DescriptorSet set;
    set.attributes = h5::ReadAttributes(file);
    CheckKind(path, set.attributes, "descriptors");
    std::vector<hsize_t> dims, hypothesis_dims, frontal_dims;
    set.descriptors = h5::ReadFloat(file, path, "descriptors", &dims);
    if (dims.size() != 2) throw Error(path + ": /descriptors must be [N,D]");
    set.dimension = static_cast<int>(dims[1]);
    const auto dimension_attribute = set.attributes.find("dimension");
    if (dimension_attribute == set.attributes.end() ||
        dimension_attribute->second != std::to_string(set.dimension)) {
      throw Error(path + ": attribute 'dimension' is missing or disagrees with /descriptors");
    }
    const size_t rows = dims[0];
    set.label = h5::ReadInt8(file, path, "label");
    set.subject = h5::ReadStrings(file, path, "subject");
    set.view = h5::ReadInt8(file, path, "view");
    set.hypothesis_deg = h5::ReadFloat(file, path, "hypothesis_deg", &hypothesis_dims);
    set.true_front = h5::ReadInt8(file, path, "true_front");
    set.frontal_deg = h5::ReadFloat(file, path, "frontal_deg", &frontal_dims);
    set.sample_id = h5::ReadStrings(file, path, "sample_id");
    set.candidate = h5::ReadInt64(file, path, "candidate");
    h5::CheckRows(path, "label", set.label.size(), rows);
    h5::CheckRows(path, "subject", set.subject.size(), rows);
    h5::CheckRows(path, "view", set.view.size(), rows);
    h5::CheckRows(path, "hypothesis_deg", set.hypothesis_deg.size(), rows);
    h5::CheckRows(path, "true_front", set.true_front.size(), rows);
    h5::CheckRows(path, "frontal_deg", set.frontal_deg.size(), rows);
    h5::CheckRows(path, "sample_id", set.sample_id.size(), rows);
    h5::CheckRows(path, "candidate", set.candidate.size(), rows);
    return set;
  });
}

std::string StoreIntegrityProblem(const std::string& path, bool absent_ok) {
  return h5::CheckStoreIntegrity(path, absent_ok);
}

StoreAttributes ReadStoreAttributes(const std::string& path) {
  return ReadGuarded(path, [&](H5::H5File& file) { return h5::ReadAttributes(file); });
}

std::string StoreKind(const std::string& path) {
  const StoreAttributes attributes = ReadStoreAttributes(path);
  const auto it = attributes.find("cylhon_store");
  return it == attributes.end() ? "" : it->second;
}

}  // namespace cylhon
