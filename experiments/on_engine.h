// The paper's experiments that are sweeps run on the sweep engine (src/sweep): Fig. 9 (an axis over
// descriptor.radius_m), Fig. 10 (over descriptor.polyhedron) and Fig. 11 (no axis; the methods cpc,
// spc and max-spc). The train and test datasets' recorded candidates (<work_dir>/candidates) are
// adopted as they are; C and γ are the experiments' one choice (DefaultHyperParameters), fixed.
//
//   const EnginePlan plan = PlanOnEngine(context, setup, "descriptor.radius_m: 0.3, 0.5", "cpc", svm);
//   if (!RunOnEngine(context, plan)) return;              // a shard: its points are computed
//   auto scores = EngineScores(plan, point, "cpc", "test_hard");
#pragma once

#include <string>
#include <vector>

#include "classify/candidate_scores.h"
#include "experiments/pipeline.h"
#include "sweep/sweep.h"

namespace cylhon {

/// \brief The engine's plan of an experiment: `axis` ("section.key: v1, v2", or "" for none),
/// `methods` ([sweep] methods), the experiment's [descriptor] (but views: the methods choose it),
/// [svm] with `svm`'s C and γ to the last bit and no grid search, [eval] and [run] seed. Its nodes
/// are under <work_dir>/nodes.
SweepPlan PlanOnEngine(const ExperimentContext& context, const ExperimentSetup& setup,
                       const std::string& axis, const std::string& methods, const SvmOptions& svm);

/// \brief Computes (or finds done) every node of the points this process's shard owns; false for a
/// shard of several (it has filled the nodes and writes nothing), true when the results can be read.
bool RunOnEngine(const ExperimentContext& context, const SweepPlan& plan);

/// \brief The scores of `views` ("cpc" or "single") at `point` on test dataset `split`, from its
/// evaluate node.
std::vector<CandidateScore> EngineScores(const SweepPlan& plan, size_t point, const std::string& views,
                                         const std::string& split);

}  // namespace cylhon
