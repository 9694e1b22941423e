#include "descriptor/describe.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace cylhon {
namespace {

void AddRow(const Candidate& candidate, size_t index, double hypothesis_deg, bool true_front,
            DescriptorSet* out) {
  out->label.push_back(static_cast<int8_t>(candidate.label));
  out->subject.push_back(candidate.subject);
  out->view.push_back(static_cast<int8_t>(candidate.view));
  out->hypothesis_deg.push_back(static_cast<float>(hypothesis_deg));
  out->true_front.push_back(true_front ? 1 : 0);
  out->frontal_deg.push_back(candidate.label == 1 ? candidate.frontal_deg : NAN);
  out->sample_id.push_back(candidate.sample_id);
  out->candidate.push_back(static_cast<int64_t>(index));
}

}  // namespace

bool DescribesView(DescribeViews views, int view) {
  switch (views) {
    case DescribeViews::kCpc:
      return view < 0;
    case DescribeViews::kSingle:
      return view >= 0;
    case DescribeViews::kAll:
      return true;
  }
  return false;
}

std::string DescribeStats::Summary() const {
  char line[512];
  std::snprintf(
      line, sizeof line,
      "%lld of %lld candidates described -> %lld rows; skipped: %lld other view, %lld other "
      "shard, %lld too few points; %lld humans without frontal_deg; points: %lld inside, "
      "%lld outside the cylinder, %lld NaN",
      (long long)described, (long long)candidates, (long long)rows, (long long)skipped_view,
      (long long)skipped_shard, (long long)skipped_too_few, (long long)humans_without_front,
      (long long)points_inside, (long long)points_outside, (long long)points_invalid);
  return line;
}

DescriptorSet DescribeCandidates(const CandidateSet& set, const DescriptorOptions& options,
                                 const std::function<bool(size_t)>& owns, DescribeStats* stats,
                                 const std::string& source) {
  const std::string problem = options.Check();
  if (!problem.empty()) throw Error("[descriptor] " + problem);
  const CylHon describer(options);
  const std::vector<double> hypotheses_deg = HypothesisAngles(options);
  DescribeStats local;
  DescribeStats& s = stats ? *stats : local;
  s = DescribeStats();
  s.candidates = static_cast<int64_t>(set.candidates.size());

  DescriptorSet out;
  out.dimension = describer.dimension();
  out.attributes = DescriptorAttributes(options);
  const size_t row_floats = size_t(out.dimension);
  PreparedCloud cloud;  // reused: cylinder coordinates of the current candidate
  for (size_t index = 0; index < set.candidates.size(); ++index) {
    const Candidate& candidate = set.candidates[index];
    if (owns && !owns(index)) {
      ++s.skipped_shard;
      continue;
    }
    if (!DescribesView(options.views, candidate.view)) {
      ++s.skipped_view;
      continue;
    }
    if (candidate.normals_in_world.size() != candidate.points_in_world.size()) {
      throw Error(source + ": candidate " + std::to_string(index) + " (" + candidate.sample_id +
                  ", view " + std::to_string(candidate.view) + ") has " +
                  std::to_string(candidate.normals_in_world.size()) + " normals for " +
                  std::to_string(candidate.points_in_world.size()) +
                  " points (expected one oriented normal per point; a store without /normals "
                  "cannot be described)");
    }
    describer.Prepare(candidate.points_in_world, candidate.normals_in_world, &cloud);
    s.points_inside += cloud.points_inside;
    s.points_outside += cloud.points_outside;
    s.points_invalid += cloud.points_invalid;
    if (cloud.points_inside < options.min_points) {
      ++s.skipped_too_few;
      continue;
    }
    std::vector<double> rows_deg = hypotheses_deg;
    const bool human = candidate.label == 1;
    const bool add_true_front =
        human && options.true_front_rows && std::isfinite(candidate.frontal_deg);
    if (human && options.true_front_rows && !add_true_front) ++s.humans_without_front;
    if (add_true_front) rows_deg.push_back(candidate.frontal_deg);
    const size_t first = out.descriptors.size();
    out.descriptors.resize(first + rows_deg.size() * row_floats);
    describer.DescribeAll(cloud, rows_deg, out.descriptors.data() + first);
    for (size_t k = 0; k < rows_deg.size(); ++k) {
      AddRow(candidate, index, rows_deg[k], add_true_front && k + 1 == rows_deg.size(), &out);
    }
    ++s.described;
    s.rows += static_cast<int64_t>(rows_deg.size());
  }
  return out;
}

StoreAttributes DescriptorAttributes(const DescriptorOptions& options) {
  const auto& binding = DescriptorOptionsBinding();
  StoreAttributes attributes;
  attributes["descriptor_options"] = binding.Format(options);
  for (const KeySpec& key : binding.spec().keys) {
    attributes["descriptor." + key.key] = key.format(&options);
  }
  attributes["block_order"] = BlockOrderText();
  attributes["dimension"] = std::to_string(options.dimension());
  attributes["faces"] = std::to_string(options.faces());
  const Polyhedron polyhedron = MakePolyhedron(options.polyhedron);
  std::string normals;
  char value[96];
  for (const Eigen::Vector3f& normal : polyhedron.face_normals) {
    std::snprintf(value, sizeof value, "%s%.9g %.9g %.9g", normals.empty() ? "" : "; ", normal.x(),
                  normal.y(), normal.z());
    normals += value;
  }
  attributes["face_normals"] = normals;  // in the cylinder frame, x = hypothesised front, z = up
  return attributes;
}

}  // namespace cylhon
