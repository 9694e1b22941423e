// cylhon info FILE_OR_DIR: what a recording folder, a cylhon .h5 store or a single input file
// (.oni, .pcd, calibration .yml, config .ini, model .svm; info_files.cpp) holds. Reads the whole
// file through the same readers the stages use, so a bad file is refused here exactly as it would
// be there.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "cli/command.h"
#include "cli/info_files.h"
#include "core/error.h"
#include "io/calibration_file.h"
#include "io/preview.h"
#include "io/recording.h"
#include "io/stores.h"

namespace cylhon::cli {
namespace {

namespace fs = std::filesystem;

void PrintAttributes(const StoreAttributes& attributes) {
  for (const auto& [key, value] : attributes) {
    std::string shown = value;
    const auto newline = shown.find('\n');
    const bool multi_line = newline != std::string::npos && newline + 1 < shown.size();
    if (newline != std::string::npos) shown = shown.substr(0, newline);
    if (shown.size() > 90) shown = shown.substr(0, 87) + "...";
    std::printf("  %-24s %s%s\n", key.c_str(), shown.c_str(), multi_line ? " ..." : "");
  }
}

std::string LabelName(int label) {
  return label == 1 ? "human" : label == 0 ? "object" : "remnant";
}

// The goal: every labelled frame of the source recording should yield one candidate per
// label matched to its subject; the frames that do not are listed (labels.csv of
// `source_recording`).
void PrintFrameAccounting(const CandidateSet& set) {
  const auto source = set.attributes.find("source_recording");
  const auto shard = set.attributes.find("shard");
  if (source == set.attributes.end()) return;
  const std::string labels_path = source->second + "/labels.csv";
  if (shard != set.attributes.end() && shard->second != "1/1") {
    std::printf("  frame accounting: shard %s holds part of the frames (merge the shards first)\n",
                shard->second.c_str());
    return;
  }
  if (!fs::is_regular_file(labels_path)) {
    std::printf("  frame accounting: %s not found from here (run info where reconstruct ran)\n",
                labels_path.c_str());
    return;
  }
  std::map<std::string, int> matched;
  for (const auto& candidate : set.candidates) {
    if (candidate.view == -1 && candidate.label >= 0) ++matched[candidate.sample_id];
  }
  // sample id -> its subject's label (the frame's first row) and how many labels it has (clutter)
  std::map<std::string, std::pair<const FrameLabel*, int>> labelled;
  const std::vector<FrameLabel> labels = ReadLabels(labels_path);
  for (const auto& label : labels) {
    if (label.label_class != "human" && label.label_class != "object") continue;
    auto& entry = labelled.emplace(label.SampleId(), std::make_pair(&label, 0)).first->second;
    ++entry.second;
  }
  std::vector<std::string> others;
  for (const auto& [sample_id, entry] : labelled) {
    const auto found = matched.find(sample_id);
    const int count = found == matched.end() ? 0 : found->second;
    if (count == entry.second) continue;
    others.push_back(sample_id + " (" + entry.first->label_class + " " + entry.first->subject +
                     "): " + std::to_string(count) + " of " + std::to_string(entry.second) +
                     " labels matched");
  }
  std::printf("  labelled frames with one matched candidate per label: %zu of %zu (%.1f %%)\n",
              labelled.size() - others.size(), labelled.size(),
              labelled.empty() ? 0.0 : 100.0 * (labelled.size() - others.size()) / labelled.size());
  constexpr size_t kListed = 30;
  for (size_t i = 0; i < others.size() && i < kListed; ++i)
    std::printf("    %s\n", others[i].c_str());
  if (others.size() > kListed) std::printf("    ... and %zu more\n", others.size() - kListed);
}

void InfoCandidates(const std::string& path) {
  const CandidateSet set = ReadCandidates(path);
  std::map<int, int> by_view;
  std::map<std::string, int> by_label;
  std::set<std::string> samples, subjects;
  size_t points = 0, empty = 0;
  for (const auto& candidate : set.candidates) {
    ++by_view[candidate.view];
    if (candidate.view == -1) ++by_label[LabelName(candidate.label)];
    samples.insert(candidate.sample_id);
    if (!candidate.subject.empty()) subjects.insert(candidate.subject);
    points += candidate.points_in_world.size();
    empty += candidate.points_in_world.empty();
  }
  std::printf("%s: candidates store, %zu clouds, %zu points, %zu frames, %zu subjects/assets\n",
              path.c_str(), set.candidates.size(), points, samples.size(), subjects.size());
  for (const auto& [view, count] : by_view) {
    std::printf("  view %-3s %d clouds\n", view == -1 ? "CPC" : std::to_string(view).c_str(),
                count);
  }
  for (const auto& [label, count] : by_label) std::printf("  CPC %-8s %d\n", label.c_str(), count);
  if (empty) std::printf("  %zu empty clouds\n", empty);
  PrintAttributes(set.attributes);
  PrintFrameAccounting(set);
}

void InfoDescriptors(const std::string& path) {
  const DescriptorSet set = ReadDescriptors(path);
  std::map<std::string, int> by_label;
  std::set<float> hypotheses;
  std::set<int> views;
  size_t true_front = 0;
  for (size_t row = 0; row < set.rows(); ++row) {
    ++by_label[LabelName(set.label[row])];
    true_front += set.true_front[row];
    if (!set.true_front[row]) hypotheses.insert(set.hypothesis_deg[row]);
    views.insert(set.view[row]);
  }
  std::printf(
      "%s: descriptors store, %zu rows x D = %d, %zu hypotheses, %zu true-front rows, %zu views\n",
      path.c_str(), set.rows(), set.dimension, hypotheses.size(), true_front, views.size());
  for (const auto& [label, count] : by_label) std::printf("  %-8s %d rows\n", label.c_str(), count);
  PrintAttributes(set.attributes);
}

void InfoRecording(const std::string& dir) {
  const RecordingInfo info = ReadRecordingInfo(dir);
  std::printf("%s: recording, %d Kinects %dx%d @ %d fps, %zu sessions, ONI %s, PCD %s\n",
              dir.c_str(), info.kinect_count, info.width, info.height, info.fps,
              info.sessions.size(), info.has_oni ? "yes" : "no", info.has_pcd ? "yes" : "no");
  std::printf("  provenance: %s\n", info.provenance.c_str());
  const std::string initial = dir + "/calibration_initial.yml";
  const Calibration calibration = ReadCalibration(initial);
  CheckKinectCount(calibration, info.kinect_count, initial);
  std::printf("  calibration_initial.yml: %zu Kinects\n", calibration.kinects.size());
  for (const char* optional : {"calibration.yml", "ground_truth.yml"}) {
    if (fs::exists(dir + "/" + optional)) std::printf("  %s present\n", optional);
  }
  int missing = 0;
  for (const auto& session : info.sessions) {
    for (int kinect = 1; kinect <= info.kinect_count; ++kinect) {
      const std::string oni_path = SessionOniPath(dir, session, kinect);
      if (!info.has_oni) continue;
      if (!fs::exists(oni_path)) {
        if (missing++ < 5) std::printf("  missing %s\n", oni_path.c_str());
      } else {
        ValidateOniFile(oni_path);
      }
    }
  }
  if (info.has_calibration_target) {
    for (int kinect = 1; kinect <= info.kinect_count; ++kinect) {
      if (!fs::exists(CalibrationOniPath(dir, kinect))) {
        if (missing++ < 5) std::printf("  missing %s\n", CalibrationOniPath(dir, kinect).c_str());
      } else {
        ValidateOniFile(CalibrationOniPath(dir, kinect));
      }
    }
  }
  // labels.csv is optional: a user's own recording (`cylhon import`) has none.
  if (!fs::is_regular_file(dir + "/labels.csv")) {
    std::printf(
        "  labels.csv: none (a recording without ground truth: reconstruct, describe and "
        "detect run, evaluate cannot score)\n");
    if (missing) throw Error(dir + ": " + std::to_string(missing) + " recording files are missing");
    return;
  }
  const auto labels = ReadLabels(dir + "/labels.csv");
  std::map<std::string, std::map<std::string, int>> counts;
  std::map<std::string, std::set<std::string>> subjects;
  std::map<std::string, std::map<std::string, int>> poses;  // split -> pose -> human frames
  std::map<std::string, int> makehuman;                     // split -> MakeHuman human frames
  // split -> subject frames by visible fraction (< 0.4, 0.4–0.9, >= 0.9, unmeasured), and with an
  // object within 0.5 m (the benchmark's KITTI-like difficulty)
  std::map<std::string, std::array<int, 4>> visibility;
  std::map<std::string, int> crowded;
  for (const auto& label : labels) {
    ++counts[label.split][label.label_class];
    subjects[label.split].insert(label.subject);
    if (!std::isnan(label.visible_fraction) || label.label_class == "human") {
      const double v = label.visible_fraction;
      auto& bins = visibility[label.split];
      if (!std::isnan(v) || !std::isnan(label.nearest_object_m)) {
        ++bins[std::isnan(v) ? 3 : v < 0.4 ? 0 : v < 0.9 ? 1 : 2];
        crowded[label.split] += label.nearest_object_m < 0.5;
      }
    }
    if (label.label_class == "human") {
      ++poses[label.split][label.pose.empty() ? "?" : label.pose];
      makehuman[label.split] += label.subject.rfind("mh-", 0) == 0;
    }
  }
  std::printf("  labels.csv: %zu frames\n", labels.size());
  for (const auto& [split, by_class] : counts) {
    std::printf("    %-10s", split.c_str());
    for (const auto& [label_class, count] : by_class)
      std::printf(" %s %d", label_class.c_str(), count);
    std::printf("  (%zu subjects/assets)\n", subjects[split].size());
    if (poses.count(split)) {
      const int humans = by_class.count("human") ? by_class.at("human") : 0;
      std::printf("      people: %d MakeHuman, %d Sweet Home 3D; poses:", makehuman[split],
                  humans - makehuman[split]);
      for (const auto& [pose, count] : poses[split]) std::printf(" %s %d", pose.c_str(), count);
      std::printf("\n");
    }
    if (visibility.count(split)) {
      const auto& bins = visibility[split];
      std::printf(
          "      subjects visible < 0.4: %d, 0.4-0.9: %d, >= 0.9: %d%s; an object within 0.5 m: "
          "%d\n",
          bins[0], bins[1], bins[2],
          bins[3] ? (", unmeasured: " + std::to_string(bins[3])).c_str() : "", crowded[split]);
    }
  }
  if (missing) throw Error(dir + ": " + std::to_string(missing) + " recording files are missing");
}

int RunInfo(const CommandContext& context) {
  const std::string path = RequiredArg(context, "path");
  if (!fs::exists(path)) throw Error(path + ": no such file or folder");
  if (fs::is_directory(path)) {
    InfoRecording(path);
    if (context.args.count("preview")) {
      const std::string png = context.args["preview"].as<std::string>();
      WriteRecordingPreview(path, context.args["session"].as<std::string>(),
                            context.args["frame"].as<int>(), png);
      std::printf("  preview: %s\n", png.c_str());
    }
    return 0;
  }
  if (InfoSingleFile(path)) return 0;
  const std::string kind = StoreKind(path);
  if (kind == "candidates") {
    InfoCandidates(path);
  } else if (kind == "descriptors") {
    InfoDescriptors(path);
  } else if (kind.empty()) {
    throw Error(path + ": an HDF5 file, but not a cylhon store (no cylhon_store attribute)");
  } else {
    std::printf("%s: %s store\n", path.c_str(), kind.c_str());
    PrintAttributes(ReadStoreAttributes(path));
  }
  return 0;
}

const bool kRegistered = RegisterCommand(
    {"info",
     "what a recording, .h5 store, .oni, .pcd, .yml, .ini or .svm holds (refuses bad files)",
     "cylhon info FILE_OR_DIR [--preview sheet.png [--session S] [--frame F]]",
     [](po::options_description& options) {
       options.add_options()("path", po::value<std::string>(),
                             "a recording folder, a .h5 store, or an .oni, .pcd, calibration .yml, "
                             "config .ini or model .svm (or .svm.xz) file")(
           "preview", po::value<std::string>(),
           "recording: write a PNG contact sheet (depth + RGB per Kinect, top view of the fused "
           "cloud)")("session", po::value<std::string>()->default_value(""),
                     "preview: session (default: the first)")(
           "frame", po::value<int>()->default_value(0), "preview: frame index within the session");
     },
     {"path"},
     false,
     RunInfo});

}  // namespace
}  // namespace cylhon::cli
