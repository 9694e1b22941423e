#include "descriptor/scan_negatives.h"

#include <cmath>

#include "core/error.h"
#include "core/rng.h"
#include "descriptor/describe.h"

namespace cylhon {

std::string ScanNegativeOptions::Check() const {
  if (min_shift_m > max_shift_m) return "min_shift_m exceeds max_shift_m";
  if (per_human > 16) return "per_human: at most 16";
  return "";
}

const OptionsBinding<ScanNegativeOptions>& ScanNegativesBinding() {
  static const auto* binding = [] {
    using O = ScanNegativeOptions;
    auto* b = new OptionsBinding<O>(
        "scan_negatives",
        "Negatives the dense scan meets (cylhon describe): per human candidate, cylinders whose "
        "axis is shifted off the person, described over its points as object rows");
    b->Int("per_human", &O::per_human, 0, 16,
           "shifted cylinders per human candidate (0: none; the paper's training has none)")
        .Real("min_shift_m", &O::min_shift_m, 0.0, 5.0,
              "smallest shift of the axis from the person's centroid (m); keep it above the "
              "distance a detection may miss a person by")
        .Real("max_shift_m", &O::max_shift_m, 0.0, 5.0, "largest shift (m)")
        .Int("min_points", &O::min_points, 1, 100000000,
             "a shifted cylinder holding fewer valid points gives no rows ([scan] min_points)")
        .Int("seed", &O::seed, 0, 2147483647, "seed of the shifts (with each sample's id)")
        .Check([](const O& options) { return options.Check(); });
    return b;
  }();
  return *binding;
}

std::vector<Eigen::Vector2d> ShiftedAxes(const Candidate& candidate,
                                         const ScanNegativeOptions& options) {
  const Eigen::Vector2d centre =
      CylinderAxisXY(candidate.points_in_world, candidate.normals_in_world);
  Rng rng(SeedFor(
      static_cast<uint64_t>(options.seed),
      candidate.sample_id + "/" + std::to_string(candidate.view) + "/" + candidate.subject));
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Eigen::Vector2d> axes;
  for (int k = 0; k < options.per_human; ++k) {
    const double distance =
        options.min_shift_m + unit(rng) * (options.max_shift_m - options.min_shift_m);
    const double azimuth = 2 * M_PI * unit(rng);
    axes.push_back(centre + distance * Eigen::Vector2d(std::cos(azimuth), std::sin(azimuth)));
  }
  return axes;
}

DescriptorSet DescribeScanNegatives(const CandidateSet& set, const DescriptorOptions& descriptor,
                                    const ScanNegativeOptions& options,
                                    const std::function<bool(size_t)>& owns, int64_t* shifts) {
  const std::string problem = options.Check();
  if (!problem.empty()) throw Error("[scan_negatives] " + problem);
  const CylHon describer(descriptor);
  const std::vector<double> hypotheses_deg = HypothesisAngles(descriptor);
  DescriptorSet out;
  out.dimension = describer.dimension();
  out.attributes = DescriptorAttributes(descriptor);
  const size_t row_floats = size_t(out.dimension);
  int64_t made = 0;
  PreparedCloud cloud;
  for (size_t index = 0; index < set.candidates.size() && options.per_human > 0; ++index) {
    const Candidate& candidate = set.candidates[index];
    if (candidate.label != 1 || (owns && !owns(index)) ||
        !DescribesView(descriptor.views, candidate.view))
      continue;
    if (candidate.normals_in_world.size() != candidate.points_in_world.size()) continue;
    const std::vector<Eigen::Vector2d> axes = ShiftedAxes(candidate, options);
    for (int k = 0; k < options.per_human; ++k) {
      const Eigen::Vector2d& axis = axes[k];
      describer.PrepareAt(candidate.points_in_world, candidate.normals_in_world, axis, &cloud);
      if (cloud.points_inside < options.min_points) continue;
      ++made;
      const size_t first = out.descriptors.size();
      out.descriptors.resize(first + hypotheses_deg.size() * row_floats);
      describer.DescribeAll(cloud, hypotheses_deg, out.descriptors.data() + first);
      for (size_t h = 0; h < hypotheses_deg.size(); ++h) {
        out.label.push_back(0);
        out.subject.push_back(candidate.subject);
        out.view.push_back(static_cast<int8_t>(candidate.view));
        out.hypothesis_deg.push_back(static_cast<float>(hypotheses_deg[h]));
        out.true_front.push_back(0);
        out.frontal_deg.push_back(NAN);
        out.sample_id.push_back(candidate.sample_id + "#shift" + std::to_string(k));
        out.candidate.push_back(-1 - (16 * static_cast<int64_t>(index) + k));
      }
    }
  }
  if (shifts != nullptr) *shifts = made;
  return out;
}

}  // namespace cylhon
