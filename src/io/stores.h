// HDF5 stores (DESIGN §4.4), readable with h5py. Writers go to a temporary name and rename when
// complete; readers check every dataset's shape and type and name the file and dataset when wrong.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cylhon {

/// \brief String attributes stored on the root group: options, config text, source, git commit, ...
using StoreAttributes = std::map<std::string, std::string>;

/// \brief One candidate cloud: a CPC cluster (view = -1) or the part of it Kinect i saw (view = i).
struct Candidate {
  std::vector<Eigen::Vector3f> points_in_world;   // metres, world frame (floor z = 0, z up)
  std::vector<Eigen::Vector3f> normals_in_world;  // unit, oriented towards the sensor that saw the point
  int view = -1;                  // -1 = complete point cloud, i >= 1 = single Kinect i
  std::string sample_id;          // "session/frame"
  int label = -1;                 // 1 human, 0 object, -1 matched to nothing (background remnant)
  std::string subject;            // subject or asset id of the matched label, "" for none
  float frontal_deg = NAN;        // world azimuth of the front (deg, about z), NaN for objects
};

/// \brief candidates.h5: /points, /normals [M,3], /offsets [K+1], /view, /sample_id, /label,
/// /subject, /frontal_deg; attributes on the root.
struct CandidateSet {
  std::vector<Candidate> candidates;
  StoreAttributes attributes;
};

/// \brief descriptors.h5: one row per (candidate, view, hypothesis), plus the true-front rows.
struct DescriptorSet {
  int dimension = 0;                  // D
  std::vector<float> descriptors;     // row-major [N, D]
  std::vector<int8_t> label;          // 1 human, 0 object, -1 remnant
  std::vector<std::string> subject;
  std::vector<int8_t> view;           // -1 CPC, i single Kinect i
  std::vector<float> hypothesis_deg;  // world azimuth of the hypothesised front
  std::vector<int8_t> true_front;     // 1 on a human's extra row at its true frontal direction
  std::vector<float> frontal_deg;     // NaN for objects
  std::vector<std::string> sample_id;
  std::vector<int64_t> candidate;     // index of the source candidate in candidates.h5
  StoreAttributes attributes;

  size_t rows() const { return label.size(); }
  const float* Row(size_t row) const { return descriptors.data() + row * dimension; }
  /// \brief Appends every row of `other` (dimensions must agree).
  void Append(const DescriptorSet& other);
};

void WriteCandidates(const std::string& path, const CandidateSet& set);
CandidateSet ReadCandidates(const std::string& path);

void WriteDescriptors(const std::string& path, const DescriptorSet& set);
DescriptorSet ReadDescriptors(const std::string& path);

/// \brief The kind of store at `path` ("candidates", "descriptors", "scores", or "" when not ours),
/// from its `cylhon_store` attribute; throws when it is not an HDF5 file.
std::string StoreKind(const std::string& path);
/// \brief "" when the store's integrity record (size + checksum, core/integrity.h) matches its
/// bytes, else what is wrong. `absent_ok`: a store written before records existed (none) is
/// accepted.
std::string StoreIntegrityProblem(const std::string& path, bool absent_ok);
/// \brief All root attributes of an HDF5 file written by cylhon.
StoreAttributes ReadStoreAttributes(const std::string& path);

}  // namespace cylhon
