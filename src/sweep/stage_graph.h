// Inside the sweep: its stages, the config sections each one reads first, and the nodes of a point.
#pragma once

#include <string>
#include <vector>

#include "sweep/sweep.h"

namespace cylhon::sweep_detail {

/// \brief The graph's stages in order (simulate .. evaluate) and the sections each reads first; a
/// stage's node is keyed on its sections, every earlier stage's (through its parents) and [run] seed.
struct GraphStage {
  std::string name;
  std::vector<std::string> sections;
};
const std::vector<GraphStage>& GraphStages();
/// \brief The index in GraphStages() of the stage that reads `section` first, or -1 (none reads it).
int StageOfSection(const std::string& section);
/// \brief True for the sections of simulate, calibrate and reconstruct but [run] (its seed reaches
/// every stage): what recorded candidates were made with, and cannot follow.
bool MakesCandidates(const std::string& section);

/// \brief What a method describes: "cpc" (complete point clouds), "single" (each Kinect's view),
/// "esf" or "vfh" (PCL's global descriptor of the complete point clouds).
std::string ViewsOfMethod(const std::string& method);
/// \brief "CPC", "SPC", "Max-SPC", "ESF", "VFH".
std::string MethodLabel(const std::string& method);

struct Node {
  std::string stage;
  std::string dir;          // <work_dir>/<stage>/<name>-<hash>
  std::string record;       // node.ini: what the hash is of (stage, code, options, parents)
  std::string config_text;  // the stage's config.ini
  std::vector<std::string> args;  // `cylhon <args>`, config and threads added when run
  std::string adopted;            // recorded candidates standing for a reconstruct node: never run
  bool adopted_chain = false;     // this node or an ancestor is adopted candidates
  std::string Output() const;     // the file or folder the stage writes (or the adopted store)
};

/// \brief The nodes of one point in dependency order. The evaluate nodes come last, one per
/// (views, test dataset), in the order of ViewsNeeded(plan) then plan.datasets.
std::vector<Node> PointNodes(const SweepPlan& plan, size_t point);
/// \brief What the plan's methods describe, in the order cpc, single, esf, vfh.
std::vector<std::string> ViewsNeeded(const SweepPlan& plan);
/// \brief The evaluate node of (views, test dataset) among PointNodes' result.
const Node& EvaluateNode(const SweepPlan& plan, const std::vector<Node>& nodes,
                         const std::string& views, const std::string& dataset);
/// \brief True when the node's record is in place and is this node's.
bool NodeDone(const Node& node);

}  // namespace cylhon::sweep_detail
