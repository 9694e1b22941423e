// `cylhon experiment detection`: every person of whole recordings
// (<work_dir>/recordings/<dataset>: crowd, scenes), found by the dense scan, by the clusters, and
// by PCL's people detector SC (each Kinect alone, per Kinect and their mean, as table2's
// PCL-people-SC) and CC (the Kinects' detections merged by floor NMS, detect/detect.h), scored
// against labels.csv's people by one-to-one Hungarian matching within
// [experiment] detection_match_radius_m on the floor (eval/detection_metrics.h).
//
// Thresholds: scan and clusters keep every detection down to detection_min_score (the PR curves and
// AP use them all) and decide at [eval] threshold (the SVM's P(human)); PCL people keep every
// person cluster PCL scores and decide at detection_pcl_threshold (table2's max-F1 choice on
// train candidates, results/table2/baselines.ini). Models: the shipped ones for the recording's
// Kinect count (detect/default_models.h), or detection_models_dir's cpc.svm / spc.svm.
//
// Outputs (results/detection/): metrics.csv (one row per dataset × method × setting, bootstrap
// intervals over frames), pr.csv + pr.png (scripts/plot_pr.py), table.md (what wins where, from
// the numbers), detection.ini ([scan] and [reconstruct] as used), run.ini, commit.txt; all
// byte-stable for one config. timing.txt (CPU seconds per frame per method) is not.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>

#include "classify/model_descriptors.h"
#include "classify/svm_model.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "descriptor/describe.h"
#include "detect/default_models.h"
#include "detect/detect.h"
#include "eval/detection_metrics.h"
#include "experiments/pipeline.h"
#include "experiments/single_camera.h"
#include "io/calibration_file.h"
#include "io/recording.h"

#ifndef CYLHON_SOURCE_DIR
#define CYLHON_SOURCE_DIR "."
#endif

namespace cylhon {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kMethods = {"scan",          "clusters",    "pcl-people-sc",
                                           "pcl-people-cc", "scan-linear", "scan-cascade"};

// One row of metrics.csv.
struct MethodResult {
  std::string dataset;
  std::string method;
  std::string setting;
  double threshold = 0;
  int frames = 0;
  DetectionSummary summary;
  bool mean_of_kinects = false;  // a mean row: point values only, no curve
};

std::string Fixed(double value, int decimals) {
  if (std::isnan(value)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string ModelPath(const ExperimentOptions& options, int kinect_count) {
  if (options.detection_models_dir.empty()) return FindDefaultModel(kinect_count);
  const std::string base =
      options.detection_models_dir + "/" +
      DefaultModelFileName(DefaultModelFor(kinect_count));  // cpc.svm.xz / spc.svm.xz
  if (fs::is_regular_file(base)) return base;
  const std::string plain = base.substr(0, base.size() - 3);
  if (fs::is_regular_file(plain)) return plain;
  throw Error(base + ": missing ([experiment] detection_models_dir names a folder with " +
              DefaultModelFileName(DefaultModelFor(kinect_count)) + " or the same without .xz)");
}

// The model must have been trained on descriptors laid out as [descriptor] says (as cmd_detect).
void CheckLayout(const std::string& model_path, const DescriptorOptions& options) {
  const std::string layout_path = ModelLayoutPath(model_path);
  if (!fs::is_regular_file(layout_path)) {
    spdlog::warn("detection: {} has no {}: its layout is not checked", model_path, layout_path);
    return;
  }
  DescriptorSet layout_of;
  layout_of.dimension = options.dimension();
  layout_of.attributes = DescriptorAttributes(options);
  CheckSameLayout(DescriptorLayout(layout_of),
                  ParseModelLayout(ReadTextFile(layout_path), layout_path),
                  "the [descriptor] options", layout_path);
}

// Detections of one method grouped into labelled frames: every frame of labels.csv (its human
// rows are the people) and every frame a detection came from.
std::vector<DetectionFrame> Frames(const std::vector<FrameLabel>& labels,
                                   const std::vector<DetectionRow>& rows) {
  std::map<std::string, DetectionFrame> frames;
  for (const FrameLabel& label : labels) {
    DetectionFrame& frame = frames[label.SampleId()];
    if (label.label_class == "human")
      frame.people.push_back({label.x_m, label.y_m, label.frontal_deg});
  }
  for (const DetectionRow& row : rows) {
    FrameLabel id;
    id.session = row.session;
    id.frame = row.frame;
    frames[id.SampleId()].detections.push_back(
        {row.detection.x_m, row.detection.y_m, row.detection.score, row.detection.facing_deg});
  }
  std::vector<DetectionFrame> out;
  for (auto& [sample_id, frame] : frames) out.push_back(std::move(frame));
  return out;
}

// The rows of one Kinect (pcl-people SC).
std::vector<DetectionRow> OfKinect(const std::vector<DetectionRow>& rows, int kinect) {
  std::vector<DetectionRow> out;
  for (const DetectionRow& row : rows)
    if (row.kinect == kinect) out.push_back(row);
  return out;
}

MethodResult Evaluate(const ExperimentSetup& setup, const std::string& dataset,
                      const std::string& method, const std::string& setting, double threshold,
                      const std::vector<DetectionFrame>& frames) {
  MethodResult result;
  result.dataset = dataset;
  result.method = method;
  result.setting = setting;
  result.threshold = threshold;
  result.frames = int(frames.size());
  result.summary = SummariseDetections(
      frames, threshold, setup.experiment.detection_match_radius_m, setup.eval.bootstrap_replicates,
      StableHash(dataset + "|" + method + "|" + setting, setup.seed), setup.eval.interval_level);
  spdlog::info("detection {} {} {}: P {:.3f} R {:.3f} F {:.3f} AP {:.3f} MODA {:.3f}", dataset,
               method, setting, result.summary.precision.value, result.summary.recall.value,
               result.summary.f1.value, result.summary.average_precision.value,
               result.summary.moda.value);
  return result;
}

// The mean of the per-Kinect SC rows (table2's "mean of kinects").
MethodResult MeanOfKinects(const std::vector<MethodResult>& per_kinect) {
  MethodResult mean = per_kinect.front();
  mean.setting = "mean of kinects";
  mean.mean_of_kinects = true;
  mean.summary = DetectionSummary();
  const double n = double(per_kinect.size());
  double sums[7] = {0, 0, 0, 0, 0, 0, 0};
  for (const MethodResult& row : per_kinect) {
    const DetectionSummary& s = row.summary;
    const double values[7] = {
        s.precision.value,         s.recall.value, s.f1.value,
        s.average_precision.value, s.moda.value,   double(s.counts.detections),
        double(s.counts.matched)};
    for (int i = 0; i < 7; ++i) sums[i] += values[i] / n;
  }
  const auto point = [](double value) { return Interval{value, value, value}; };
  mean.summary.precision = point(sums[0]);
  mean.summary.recall = point(sums[1]);
  mean.summary.f1 = point(sums[2]);
  mean.summary.average_precision = point(sums[3]);
  mean.summary.moda = point(sums[4]);
  mean.summary.counts.people = per_kinect.front().summary.counts.people;
  mean.summary.counts.detections = int64_t(std::llround(sums[5]));
  mean.summary.counts.matched = int64_t(std::llround(sums[6]));
  return mean;
}

std::string MetricsCsvText(const std::vector<MethodResult>& results) {
  std::string text =
      "dataset,method,setting,threshold,frames,people,detections,matched,precision,"
      "precision_low,precision_high,recall,recall_low,recall_high,f1,f1_low,f1_high,ap,ap_low,"
      "ap_high,moda,moda_low,moda_high,facing_pairs,facing_mean_deg,facing_median_deg\n";
  for (const MethodResult& r : results) {
    const DetectionSummary& s = r.summary;
    text += r.dataset + "," + r.method + "," + r.setting + "," + Fixed(r.threshold, 4) + "," +
            std::to_string(r.frames) + "," + std::to_string(s.counts.people) + "," +
            std::to_string(s.counts.detections) + "," + std::to_string(s.counts.matched);
    for (const Interval* interval :
         {&s.precision, &s.recall, &s.f1, &s.average_precision, &s.moda}) {
      text += "," + Fixed(interval->value, 4) + "," +
              (r.mean_of_kinects ? std::string() : Fixed(interval->low, 4)) + "," +
              (r.mean_of_kinects ? std::string() : Fixed(interval->high, 4));
    }
    text += "," + std::to_string(s.facing_pairs) + "," + Fixed(s.facing_mean_deg, 2) + "," +
            Fixed(s.facing_median_deg, 2) + "\n";
  }
  return text;
}

std::string PrCsvText(const std::vector<MethodResult>& results) {
  std::string text = "dataset,method,setting,threshold,precision,recall\n";
  for (const MethodResult& r : results) {
    for (const PrPoint& point : r.summary.curve) {
      text += r.dataset + "," + r.method + "," + r.setting + "," + Fixed(point.threshold, 6) + "," +
              Fixed(point.precision, 6) + "," + Fixed(point.recall, 6) + "\n";
    }
  }
  return text;
}

const MethodResult* Find(const std::vector<MethodResult>& results, const std::string& dataset,
                         const std::string& method, const std::string& setting = "") {
  for (const MethodResult& r : results) {
    if (r.dataset == dataset && r.method == method && (setting.empty() || r.setting == setting))
      return &r;
  }
  return nullptr;
}

// One paragraph per dataset: the best AP, F and MODA, and the question the experiment asks (does
// the scan beat the clusters in recall at equal precision?) from the PR curves.
std::string Verdicts(const std::vector<MethodResult>& results, const std::string& dataset) {
  std::string text;
  const auto best = [&](const char* what, auto value) {
    const MethodResult* winner = nullptr;
    for (const MethodResult& r : results) {
      if (r.dataset != dataset || r.mean_of_kinects || std::isnan(value(r))) continue;
      if (winner == nullptr || value(r) > value(*winner)) winner = &r;
    }
    if (winner == nullptr) return std::string();
    return std::string(what) + " " + winner->method +
           (winner->method == "pcl-people-sc" ? " " + winner->setting : std::string()) + " (" +
           Fixed3(value(*winner)) + ")";
  };
  text += "On " + dataset + ", the highest " +
          best("AP:", [](const MethodResult& r) { return r.summary.average_precision.value; }) +
          "; " + best("F:", [](const MethodResult& r) { return r.summary.f1.value; }) + "; " +
          best("MODA:", [](const MethodResult& r) { return r.summary.moda.value; }) + ".";
  const MethodResult* scan = Find(results, dataset, "scan");
  const MethodResult* clusters = Find(results, dataset, "clusters");
  if (scan && clusters) {
    const double scan_p = scan->summary.precision.value, scan_r = scan->summary.recall.value;
    const double clusters_p = clusters->summary.precision.value;
    const double clusters_r = clusters->summary.recall.value;
    const double scan_at_clusters = RecallAtPrecision(scan->summary.curve, clusters_p);
    const double clusters_at_scan = RecallAtPrecision(clusters->summary.curve, scan_p);
    // Scan beats clusters when it is at least as good at both precisions and better at one.
    const double at_clusters = scan_at_clusters - clusters_r, at_scan = scan_r - clusters_at_scan;
    const bool defined = !std::isnan(clusters_p) && !std::isnan(scan_p);
    std::string verdict;
    if (!defined) {
      verdict = "and clusters cannot be compared (one made no detection at its threshold)";
    } else if (at_clusters >= 0 && at_scan >= 0 && at_clusters + at_scan > 0) {
      verdict = "beats clusters in recall at equal precision";
    } else if (at_clusters <= 0 && at_scan <= 0 && at_clusters + at_scan < 0) {
      verdict =
          "does not beat clusters in recall at equal precision (clusters are at least as "
          "good at both)";
    } else if (at_clusters == 0 && at_scan == 0) {
      verdict = "and clusters tie at both precisions";
    } else {
      verdict = "and clusters each win at one of the two precisions (no clear winner)";
    }
    text += " At clusters' precision " + Fixed3(clusters_p) + " (recall " + Fixed3(clusters_r) +
            "), scan reaches recall " + Fixed3(scan_at_clusters) + "; at scan's precision " +
            Fixed3(scan_p) + " (recall " + Fixed3(scan_r) + "), clusters reach recall " +
            Fixed3(clusters_at_scan) + ": scan " + verdict + ".";
  }
  return text + "\n";
}

std::string TableMarkdown(const ExperimentSetup& setup, const std::vector<MethodResult>& results,
                          const std::vector<std::string>& datasets) {
  const ExperimentOptions& options = setup.experiment;
  std::string text =
      "# Detection — every person of whole recordings\n\n"
      "Detections are matched one-to-one to labels.csv's people within " +
      Fixed3(options.detection_match_radius_m) +
      " m on the floor (Hungarian: the most pairs, then the least total distance). P, R, F and "
      "MODA = 1 − (misses + false positives) / people at each method's threshold (scan, clusters: "
      "P(human) >= " +
      Fixed3(setup.eval.threshold) +
      "; PCL people: confidence >= " + Fixed3(options.detection_pcl_threshold) +
      ", table2's choice on train); AP: area under the PR curve of every detection (scan and "
      "clusters down to " +
      Fixed3(options.detection_min_score) +
      "), every-point interpolation (VOC 2010+). pcl-people-sc: each Kinect alone (and their "
      "mean, as table2's SC); pcl-people-cc: the Kinects' detections merged by floor NMS. "
      "Facing error: |facing − frontal| of matched detections (PCL estimates none). " +
      std::to_string(setup.eval.bootstrap_replicates) +
      " bootstrap resamples of frames give the intervals in metrics.csv; PR curves in pr.png.\n\n"
      "| dataset | method | setting | people | detections | P | R | F | AP | MODA | facing "
      "mean / median (°) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MethodResult& r : results) {
    const DetectionSummary& s = r.summary;
    text += "| " + r.dataset + " | " + r.method + " | " + r.setting + " | " +
            std::to_string(s.counts.people) + " | " + std::to_string(s.counts.detections) + " | " +
            Fixed3(s.precision.value) + " | " + Fixed3(s.recall.value) + " | " +
            Fixed3(s.f1.value) + " | " + Fixed3(s.average_precision.value) + " | " +
            Fixed3(s.moda.value) + " | " + Fixed(s.facing_mean_deg, 1) + " / " +
            Fixed(s.facing_median_deg, 1) + " |\n";
  }
  text += "\n";
  for (const std::string& dataset : datasets) text += Verdicts(results, dataset) + "\n";
  return text;
}

void PlotPr(const ExperimentContext& context) {
  const std::string dir = context.out_dir;
  const std::string script = std::string(CYLHON_SOURCE_DIR) + "/scripts/plot_pr.py";
  const std::string temp_png = dir + "/pr.tmp." + std::to_string(::getpid()) + ".png";
  const std::string command =
      "/usr/bin/python3 '" + script + "' '" + dir + "/pr.csv' '" + temp_png + "'";
  if (std::system(command.c_str()) != 0) {
    std::remove(temp_png.c_str());
    throw Error(dir + "/pr.png: plotting failed (" + command + ")");
  }
  std::error_code error;
  fs::rename(temp_png, dir + "/pr.png", error);
  if (error) throw Error(dir + "/pr.png: cannot move the finished plot into place");
}

}  // namespace

void RunDetection(const ExperimentContext& context) {
  if (!context.shard.IsWhole()) {  // no sweep points to cache: the whole run does the work
    spdlog::info("detection shard {}: nothing to cache; run without --shard",
                 context.shard.ToString());
    return;
  }
  const ExperimentSetup setup = ExperimentSetup::From(context);
  const ExperimentOptions& options = setup.experiment;
  const ReconstructOptions reconstruct = ReconstructOptionsBinding().Parse(context.config);
  ScanOptions scan = ScanOptionsBinding().Parse(context.config);
  scan.min_score = options.detection_min_score;  // everything above the floor, for the curves
  const std::vector<std::string> datasets = SplitCommaList(options.detection_datasets);
  const std::vector<std::string> methods = SplitCommaList(options.detection_methods);
  for (const std::string& method : methods) {
    if (std::find(kMethods.begin(), kMethods.end(), method) == kMethods.end())
      throw Error("[experiment] detection_methods: '" + method +
                  "' is not one of scan, clusters, pcl-people-sc, pcl-people-cc, scan-linear, "
                  "scan-cascade");
    if ((method == "scan-linear" || method == "scan-cascade") &&
        options.detection_first_pass_dir.empty())
      throw Error("[experiment] detection_methods: " + method +
                  " needs [experiment] detection_first_pass_dir (a folder with the linear models)");
  }
  const auto wants = [&](const std::string& method) {
    return std::find(methods.begin(), methods.end(), method) != methods.end();
  };
  // Every recording is checked before any work.
  for (const std::string& dataset : datasets) {
    const std::string recording = options.work_dir + "/recordings/" + dataset;
    if (!fs::is_regular_file(RecordingIniPath(recording)))
      throw Error(recording + ": recording '" + dataset +
                  "' is missing (cylhon simulate --config configs/datasets/" + dataset +
                  ".ini --out " + recording + ", or set [experiment] detection_datasets)");
    if (!fs::is_regular_file(recording + "/labels.csv"))
      throw Error(recording + "/labels.csv: missing (the detection experiment scores people)");
  }

  const std::vector<std::string> single_datasets =
      SplitCommaList(options.detection_single_datasets);
  const auto single_camera = [&](const std::string& dataset) {
    return std::find(single_datasets.begin(), single_datasets.end(), dataset) !=
           single_datasets.end();
  };
  std::vector<MethodResult> results;
  std::string timing = "# detection: CPU seconds per frame (not byte-stable; this machine)\n";
  for (const std::string& dataset : datasets) {
    const std::string recording = options.work_dir + "/recordings/" + dataset;
    const std::string calibration_path = RecordingCalibrationPath(recording);
    const Calibration calibration = ReadCalibration(calibration_path);
    const RecordingInfo info = ReadRecordingInfo(recording);
    const std::vector<FrameLabel> labels = ReadLabels(recording + "/labels.csv");
    if (single_camera(dataset)) {
      // Each Kinect alone, as a user's single camera: the single-view model, people that Kinect
      // does not see are don't-care (experiments/single_camera.h).
      const SeenPeople seen =
          SeenByEachKinect(recording, calibration, calibration_path, reconstruct, labels,
                           options.detection_single_min_points);
      const auto frames_of = [&](const std::vector<DetectionRow>& rows) {
        return SingleCameraFrames(labels, rows, seen, info.kinect_count,
                                  options.detection_match_radius_m);
      };
      const std::string model_path = ModelPath(options, 1);
      CheckLayout(model_path, setup.descriptor);
      const SvmModel model = SvmModel::Load(model_path);
      const CylinderBatchScorer scorer = [&model](const float* rows, int count, int dimension,
                                                  double* scores) {
        model.Scores(rows, count, dimension, scores);
      };
      for (const DetectMethod method : {DetectMethod::kScan, DetectMethod::kClusters}) {
        const std::string name = DetectMethodName(method);
        if (!wants(name)) continue;
        spdlog::info("detection {}: {} on each of {} Kinects alone with {}", dataset, name,
                     info.kinect_count, model_path);
        DetectStats stats;
        const std::vector<DetectionRow> rows = DetectEachKinectAlone(
            recording, calibration, calibration_path, reconstruct, setup.descriptor, scan, method,
            scorer, Shard(), &stats, setup.threads);
        results.push_back(Evaluate(setup, dataset, name, "each kinect alone", setup.eval.threshold,
                                   frames_of(rows)));
        const double frames = std::max(stats.frames, 1);
        timing += dataset + " " + name + " (each Kinect alone): " + std::to_string(stats.frames) +
                  " views, reconstruction " + Fixed(stats.seconds_reconstruct / frames, 3) +
                  " s/view, describe + score " + Fixed(stats.seconds_score / frames, 3) +
                  " s/view\n";
      }
      if (wants("pcl-people-sc")) {
        spdlog::info("detection {}: PCL people on each of {} Kinects alone", dataset,
                     info.kinect_count);
        const std::vector<DetectionRow> each = DetectPclPeopleEachKinect(
            recording, calibration, calibration_path, -INFINITY, Shard(), nullptr);
        results.push_back(Evaluate(setup, dataset, "pcl-people-sc", "each kinect alone",
                                   options.detection_pcl_threshold, frames_of(each)));
      }
      continue;
    }
    if (wants("scan-linear") || wants("scan-cascade")) {
      ExperimentOptions first_pass_options = options;
      first_pass_options.detection_models_dir = options.detection_first_pass_dir;
      const std::string linear_path = ModelPath(first_pass_options, info.kinect_count);
      const std::string full_path = ModelPath(options, info.kinect_count);
      CheckLayout(linear_path, setup.descriptor);
      CheckLayout(full_path, setup.descriptor);
      const SvmModel linear = SvmModel::Load(linear_path);
      const SvmModel full = SvmModel::Load(full_path);
      const CylinderScorer linear_scorer = [&linear](const float* row, int dimension) {
        return linear.Score(row, dimension);
      };
      const CylinderScorer full_scorer = [&full](const float* row, int dimension) {
        return full.Score(row, dimension);
      };
      for (const std::string name : {"scan-linear", "scan-cascade"}) {
        if (!wants(name)) continue;
        std::atomic<size_t> full_calls{0};
        const bool cascade = name == std::string("scan-cascade");
        const CylinderScorer scorer =
            cascade ? FirstPassScorer(linear_scorer, scan.first_pass_min_score, full_scorer,
                                      &full_calls)
                    : linear_scorer;
        const std::string setting =
            cascade ? "linear >= " + Fixed(scan.first_pass_min_score, 2) + " then rbf" : "linear";
        spdlog::info("detection {}: {} with {}{}", dataset, name, linear_path,
                     cascade ? " then " + full_path : std::string());
        DetectStats stats;
        const std::vector<DetectionRow> rows = DetectInRecording(
            recording, calibration, calibration_path, reconstruct, setup.descriptor, scan,
            DetectMethod::kScan, scorer, Shard(), &stats, nullptr, setup.threads);
        results.push_back(
            Evaluate(setup, dataset, name, setting, setup.eval.threshold, Frames(labels, rows)));
        const double frames = std::max(stats.frames, 1);
        timing += dataset + " " + name + ": " + std::to_string(stats.frames) +
                  " frames, reconstruction " + Fixed(stats.seconds_reconstruct / frames, 3) +
                  " s/frame, describe + score " + Fixed(stats.seconds_score / frames, 3) +
                  " s/frame";
        if (cascade)
          timing += ", " + std::to_string(full_calls.load()) + " of " +
                    std::to_string(stats.scored_cells * HypothesisAngles(setup.descriptor).size()) +
                    " rows to the rbf";
        timing += "\n";
      }
    }
    if (wants("scan") || wants("clusters")) {
      const std::string model_path = ModelPath(options, info.kinect_count);
      CheckLayout(model_path, setup.descriptor);
      const SvmModel model = SvmModel::Load(model_path);
      const CylinderScorer scorer = [&model](const float* row, int dimension) {
        return model.Score(row, dimension);
      };
      for (const DetectMethod method : {DetectMethod::kScan, DetectMethod::kClusters}) {
        const std::string name = DetectMethodName(method);
        if (!wants(name)) continue;
        spdlog::info("detection {}: {} with {}", dataset, name, model_path);
        DetectStats stats;
        const std::vector<DetectionRow> rows = DetectInRecording(
            recording, calibration, calibration_path, reconstruct, setup.descriptor, scan, method,
            scorer, Shard(), &stats, nullptr, setup.threads);
        results.push_back(
            Evaluate(setup, dataset, name, "svm", setup.eval.threshold, Frames(labels, rows)));
        const double frames = std::max(stats.frames, 1);
        timing += dataset + " " + name + ": " + std::to_string(stats.frames) +
                  " frames, reconstruction " + Fixed(stats.seconds_reconstruct / frames, 3) +
                  " s/frame, describe + score " + Fixed(stats.seconds_score / frames, 3) +
                  " s/frame\n";
      }
    }
    if (wants("pcl-people-sc") || wants("pcl-people-cc")) {
      spdlog::info("detection {}: PCL people on each of {} Kinects", dataset, info.kinect_count);
      DetectStats stats;
      const std::vector<DetectionRow> each = DetectPclPeopleEachKinect(
          recording, calibration, calibration_path, -INFINITY, Shard(), &stats);
      const double threshold = options.detection_pcl_threshold;
      if (wants("pcl-people-sc")) {
        std::vector<MethodResult> per_kinect;
        for (int k = 0; k < info.kinect_count; ++k) {
          per_kinect.push_back(Evaluate(setup, dataset, "pcl-people-sc",
                                        "kinect" + std::to_string(k + 1), threshold,
                                        Frames(labels, OfKinect(each, k))));
        }
        results.insert(results.end(), per_kinect.begin(), per_kinect.end());
        results.push_back(MeanOfKinects(per_kinect));
      }
      if (wants("pcl-people-cc")) {
        results.push_back(Evaluate(setup, dataset, "pcl-people-cc", "nms merged", threshold,
                                   Frames(labels, MergeKinects(each, scan.nms_radius_m))));
      }
      const double frames = std::max(stats.frames, 1);
      timing += dataset + " pcl-people (all Kinects): " + std::to_string(stats.frames) +
                " frames, " + Fixed(stats.seconds_score / frames, 3) + " s/frame\n";
    }
  }

  const std::string dir = context.out_dir;
  fs::create_directories(dir);
  WriteProvenance(context, setup);
  WriteTextFileAtomically(dir + "/metrics.csv", MetricsCsvText(results));
  WriteTextFileAtomically(dir + "/pr.csv", PrCsvText(results));
  WriteTextFileAtomically(dir + "/table.md", TableMarkdown(setup, results, datasets));
  WriteTextFileAtomically(dir + "/detection.ini",
                          "# detection: the [scan] (min_score replaced by detection_min_score) "
                          "and [reconstruct] options used\n[scan]\n" +
                              ScanOptionsBinding().Format(scan) + "[reconstruct]\n" +
                              ReconstructOptionsBinding().Format(reconstruct));
  WriteTextFileAtomically(dir + "/timing.txt", timing);
  spdlog::info("{}", timing);
  if (options.plot) PlotPr(context);
}

}  // namespace cylhon
