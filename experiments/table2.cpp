// Table 2 (paper §3.3): the 80 complex scenes (1-4 people, 3-8 objects) against HOG (OpenCV's
// people detector on each Kinect's RGB crop of a candidate: HOG-SC per Kinect and their mean,
// HOG-CC = any Kinect), PCL's people detector (Munaro et al. 2012 on each Kinect's organized cloud,
// detections matched by floor position: PCL-people-SC / -CC) and PCL's global descriptors (ESF, VFH
// with the same SVM protocol as ours). All score the same CPC candidates. The HOG and PCL-people
// thresholds are chosen (max F1) on training candidates of subject-disjoint people, never on the
// scenes.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "baselines/baseline_options.h"
#include "baselines/global_descriptors.h"
#include "baselines/hog_crop.h"
#include "baselines/pcl_people.h"
#include "baselines/scene_baselines.h"
#include "baselines/scene_sheet.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/text.h"
#include "experiments/cache_entry.h"
#include "experiments/breakdowns.h"
#include "experiments/verdicts.h"
#include "io/calibration_file.h"
#include "io/oni.h"
#include "io/recording.h"

#ifndef CYLHON_SOURCE_DIR
#define CYLHON_SOURCE_DIR "."
#endif

namespace cylhon {
namespace {

// A file inside the source tree by its path there (the same text in every checkout), else as given.
std::string SourceRelative(const std::string& path) {
  const std::string root = std::string(CYLHON_SOURCE_DIR) + "/";
  return path.rfind(root, 0) == 0 ? path.substr(root.size()) + " (in the source tree)" : path;
}

namespace fs = std::filesystem;

constexpr double kNoScore = kNoBaselineScore;

// The recording a candidate store was made from: its source_recording attribute (relative to where
// reconstruct ran), else <work_dir>/recordings/<dataset> (scripts/reproduce.sh's layout).
std::string RecordingOf(const CandidateSet& set, const ExperimentOptions& experiment,
                        const std::string& dataset) {
  const auto found = set.attributes.find("source_recording");
  if (found != set.attributes.end() && fs::is_regular_file(RecordingIniPath(found->second)))
    return found->second;
  const std::string fallback = experiment.work_dir + "/recordings/" + dataset;
  if (fs::is_regular_file(RecordingIniPath(fallback))) return fallback;
  throw Error(CandidatesPath(experiment, dataset) + ": its recording (source_recording '" +
              (found == set.attributes.end() ? std::string() : found->second) + "', or " +
              fallback + ") is missing: table2 needs the RGB frames");
}

// Per-candidate scores of one method: kinect k (>= 0), or the max over Kinects (k = -1, "CC").
std::vector<CandidateScore> MethodScores(const BaselineScores& scores,
                                         const std::vector<std::vector<double>>& table,
                                         int kinect) {
  std::vector<CandidateScore> out;
  for (size_t r = 0; r < scores.rows.size(); ++r) {
    const Candidate& cpc = *scores.rows[r].cpc;
    CandidateScore score;
    score.candidate = scores.rows[r].index;
    score.view = kinect >= 0 ? kinect + 1 : 0;
    score.sample_id = cpc.sample_id;
    score.subject = cpc.subject;
    score.label = cpc.label;
    score.frontal_deg = cpc.frontal_deg;
    score.score =
        kinect >= 0 ? table[r][kinect] : *std::max_element(table[r].begin(), table[r].end());
    out.push_back(score);
  }
  return out;
}

// BestF1Threshold over labelled candidate scores (remnants left out).
double BestThreshold(const std::vector<CandidateScore>& scores, double* best_f1) {
  std::vector<double> values;
  std::vector<bool> is_human;
  for (const auto& score : scores) {
    if (score.label != 0 && score.label != 1) continue;
    values.push_back(score.score);
    is_human.push_back(score.label == 1);
  }
  return BestF1Threshold(values, is_human, best_f1);
}

// PCL people at the person level: the person of each frame is detected when a detection (score >=
// threshold; of `kinect`, or any Kinect for -1) lies within its footprint radius + margin; any
// other detection is false (for CC, detections within match_distance_m of each other count once).
void AddPersonLevelColumns(const BaselineScores& scores, const BaselineOptions& options,
                           double threshold, int kinect, MetricsRow* row) {
  std::map<std::string, std::vector<FrameLabel>> people;
  for (const FrameLabel& label : ReadLabels(scores.recording + "/labels.csv")) {
    if (label.label_class == "human") people[label.SampleId()].push_back(label);
  }
  int64_t persons = 0, found = 0, false_detections = 0;
  for (const auto& [sample_id, detections] : scores.detections) {
    const auto& frame_people = people[sample_id];
    persons += int64_t(frame_people.size());
    std::vector<bool> person_found(frame_people.size(), false);
    std::vector<Eigen::Vector2d> false_xy;
    for (const WorldDetection& detection : detections) {
      if (detection.confidence < threshold || (kinect >= 0 && detection.kinect != kinect)) continue;
      bool matched = false;
      for (size_t p = 0; p < frame_people.size(); ++p) {
        const Eigen::Vector2d person_xy(frame_people[p].x_m, frame_people[p].y_m);
        if ((detection.floor_xy - person_xy).norm() <=
            frame_people[p].radius_m + options.person_margin_m) {
          person_found[p] = matched = true;
        }
      }
      if (matched) continue;
      bool seen = false;
      for (const auto& xy : false_xy)
        seen |= (xy - detection.floor_xy).norm() <= options.match_distance_m;
      if (!seen) false_xy.push_back(detection.floor_xy);
    }
    found += std::count(person_found.begin(), person_found.end(), true);
    false_detections += int64_t(false_xy.size());
  }
  row->Add("persons", double(persons));
  row->Add("persons_detected", double(found));
  row->Add("false_detections", double(false_detections));
  row->Add("person_recall", persons > 0 ? double(found) / persons : NAN);
  row->Add("person_precision",
           found + false_detections > 0 ? double(found) / double(found + false_detections) : NAN);
}

MetricsRow MeanRow(const std::vector<MetricsRow>& rows, const std::string& method,
                   const std::string& split) {
  MetricsRow mean;
  mean.method = method;
  mean.split = split;
  mean.setting = "mean of kinects";
  for (const auto& row : rows) {
    mean.precision += row.precision / rows.size();
    mean.recall += row.recall / rows.size();
    mean.f1 += row.f1 / rows.size();
    mean.auc += row.auc / rows.size();
  }
  return mean;
}

std::string FileIdentity(const std::string& path) {
  struct stat status {};
  if (stat(path.c_str(), &status) != 0) throw Error(path + ": cannot read");
  return path + "|" + std::to_string(status.st_size) + "|" + std::to_string(status.st_mtime);
}

// ESF / VFH rows of a dataset, cached under <work_dir>/descriptors like CachedDescriptors.
DescriptorSet CachedGlobal(const ExperimentSetup& setup, const std::string& dataset,
                           GlobalDescriptorKind kind) {
  const std::string candidates_path = CandidatesPath(setup.experiment, dataset);
  const std::string key = GlobalDescriptorName(kind) + "|" + std::to_string(setup.seed) + "|" +
                          FileIdentity(candidates_path);
  const std::string path = setup.experiment.work_dir + "/descriptors/" + dataset + "-" +
                           GlobalDescriptorName(kind) + "-" + Hex64(StableHash(key)) + ".h5";
  if (UsableCachedStore(path, key)) return ReadDescriptors(path);
  spdlog::info("table2: {} of {}", GlobalDescriptorName(kind), dataset);
  DescriptorSet set = DescribeGlobal(ReadCandidates(candidates_path), kind, setup.seed);
  set.attributes["candidates"] = candidates_path;
  set.attributes["cache_key"] = CacheKeyAttribute(key);
  WriteDescriptors(path, set);
  return set;
}

std::string PaperRow(const std::string& method, const std::string& paper, const MetricsRow* ours) {
  return "| " + method + " | " + paper + " | " +
         (ours ? Fixed3(ours->precision) + " / " + Fixed3(ours->recall) + " / " + Fixed3(ours->f1) +
                     " | " + Fixed3(ours->auc)
               : std::string("n/a | n/a")) +
         " |\n";
}

}  // namespace

void RunTable2(const ExperimentContext& context) {
  const ExperimentSetup setup = ExperimentSetup::From(context);
  const BaselineOptions options = BaselineOptionsBinding().Parse(context.config);
  const std::string scenes = options.scenes_dataset;
  const auto& binding = DescriptorOptionsBinding();
  std::vector<MetricsRow> rows, breakdown_rows;
  std::vector<LabelledRoc> curves;
  const std::vector<DifficultyLabels> labels = {ReadDifficultyLabels(setup.experiment, scenes)};
  auto add = [&](const ExperimentSetup& at, const std::vector<CandidateScore>& scores,
                 const std::string& method, const std::string& setting, bool curve) -> MetricsRow& {
    for (MetricsRow& row : BreakdownRows(at, scores, labels[0], method, scenes, setting)) {
      row.Add("threshold", at.eval.threshold);
      breakdown_rows.push_back(row);
    }
    rows.push_back(Summarise(at, scores, method, scenes, setting));
    rows.back().Add("threshold", at.eval.threshold);
    spdlog::info("table2 {} {}: P {:.3f} R {:.3f} F {:.3f} AUC {:.3f}", method, setting,
                 rows.back().precision, rows.back().recall, rows.back().f1, rows.back().auc);
    if (curve) curves.push_back(Roc(scores, method, scenes, setting));
    return rows.back();
  };

  // Ours: the paper's configuration, trained on the whole training set as in table1.
  const DescriptorSet train = SelectViews(
      CachedDescriptors(setup, setup.experiment.train_dataset, setup.descriptor), false);
  GridChoice grid;
  const SvmOptions svm = DefaultHyperParameters(setup, &grid);
  SvmOptions final_svm = svm;
  final_svm.probability = setup.svm.probability;
  const auto ours = TrainAndScore(
      setup, train, SelectViews(CachedDescriptors(setup, scenes, setup.descriptor), false),
      final_svm, "train|" + binding.Format(setup.descriptor));
  const MetricsRow ours_row = add(setup, ours, "cylhon", "paper-table1", true);

  // HOG and PCL people: thresholds on the training candidates, then the scenes.
  PclPeopleOptions pcl_options;
  pcl_options.svm_path = PclSvmPath(options);
  const PclPeopleDetector detector(pcl_options);
  std::map<std::string, std::vector<RgbImage>> no_images;
  const CandidateSet threshold_set =
      ReadCandidates(CandidatesPath(setup.experiment, options.threshold_dataset));
  const BaselineScores fit = ScoreBaselines(
      threshold_set, RecordingOf(threshold_set, setup.experiment, options.threshold_dataset),
      options.threshold_dataset, options, detector, setup.seed, options.threshold_max_frames, {},
      &no_images);
  const CandidateSet scene_set = ReadCandidates(CandidatesPath(setup.experiment, scenes));
  const std::string scene_recording = RecordingOf(scene_set, setup.experiment, scenes);
  const BaselineScores test = ScoreBaselines(scene_set, scene_recording, scenes, options, detector,
                                             setup.seed, 1 << 30, {}, &no_images);

  std::vector<CandidateScore> fit_hog, fit_pcl;
  for (int k = 0; k < fit.kinects; ++k) {
    for (const auto& score : MethodScores(fit, fit.hog, k))
      if (score.score > kNoScore) fit_hog.push_back(score);
    for (const auto& score : MethodScores(fit, fit.pcl, k)) fit_pcl.push_back(score);
  }
  double hog_fit_f1 = 0, pcl_fit_f1 = 0;
  ExperimentSetup hog_setup = setup, pcl_setup = setup;
  hog_setup.eval.threshold = BestThreshold(fit_hog, &hog_fit_f1);
  pcl_setup.eval.threshold = BestThreshold(fit_pcl, &pcl_fit_f1);
  spdlog::info("table2 thresholds (on {}): HOG {:.3f} (F {:.3f}), PCL people {:.3f} (F {:.3f})",
               options.threshold_dataset, hog_setup.eval.threshold, hog_fit_f1,
               pcl_setup.eval.threshold, pcl_fit_f1);

  std::vector<MetricsRow> hog_sc, pcl_sc;
  std::vector<std::vector<CandidateScore>> hog_sc_scores;
  for (int k = 0; k < test.kinects; ++k) {
    hog_sc_scores.push_back(MethodScores(test, test.hog, k));
    hog_sc.push_back(add(hog_setup, hog_sc_scores.back(), "HOG-SC",
                         "kinect" + std::to_string(k + 1), true));
  }
  rows.push_back(MeanRow(hog_sc, "HOG-SC", scenes));
  const MetricsRow hog_sc_mean = rows.back();
  const auto hog_cc_scores = MethodScores(test, test.hog, -1);
  const MetricsRow hog_cc = add(hog_setup, hog_cc_scores, "HOG-CC", "any kinect", true);
  for (int k = 0; k < test.kinects; ++k) {
    MetricsRow& row = add(pcl_setup, MethodScores(test, test.pcl, k), "PCL-people-SC",
                          "kinect" + std::to_string(k + 1), true);
    AddPersonLevelColumns(test, options, pcl_setup.eval.threshold, k, &row);
    pcl_sc.push_back(row);
  }
  rows.push_back(MeanRow(pcl_sc, "PCL-people-SC", scenes));
  const MetricsRow pcl_sc_mean = rows.back();
  MetricsRow& pcl_cc_row =
      add(pcl_setup, MethodScores(test, test.pcl, -1), "PCL-people-CC", "any kinect", true);
  AddPersonLevelColumns(test, options, pcl_setup.eval.threshold, -1, &pcl_cc_row);
  const MetricsRow pcl_cc = pcl_cc_row;

  // ESF and VFH: the same SVM protocol on the same candidates.
  std::map<std::string, MetricsRow> global_rows;
  for (const auto kind : {GlobalDescriptorKind::kEsf, GlobalDescriptorKind::kVfh}) {
    const std::string name = GlobalDescriptorName(kind);
    const DescriptorSet global_train = CachedGlobal(setup, setup.experiment.train_dataset, kind);
    // Cache keys name the training candidates' version: a new train.h5 retrains.
    const std::string train_key =
        FileIdentity(CandidatesPath(setup.experiment, setup.experiment.train_dataset));
    const SvmOptions global_svm = ChooseHyperParameters(
        setup, SubjectSplit(global_train, setup.experiment.validation_fraction, setup.seed, false),
        name + "-fit|" + train_key);
    SvmOptions global_final = global_svm;
    global_final.probability = setup.svm.probability;
    const auto scores = TrainAndScore(setup, global_train, CachedGlobal(setup, scenes, kind),
                                      global_final, name + "-train|" + train_key);
    global_rows[name] = add(setup, scores, name, "svm", true);
  }

  // The paper's claim: ours beats HOG-SC (each Kinect: the mean of Kinects is not one method's
  // scores) and HOG-CC, on the same CPC candidates, each at its own threshold.
  std::vector<ClaimVerdict> verdicts;
  const ComparedMethod ours_method{"cylhon", &ours, setup.eval.threshold};
  for (int k = 0; k < test.kinects; ++k) {
    const std::string name = "HOG-SC kinect" + std::to_string(k + 1);
    const auto pair = CompareOnSameCandidates(setup, "ours > " + name, scenes, ours_method,
                                              {name, &hog_sc_scores[k], hog_setup.eval.threshold});
    verdicts.insert(verdicts.end(), pair.begin(), pair.end());
  }
  const auto cc_pair = CompareOnSameCandidates(setup, "ours > HOG-CC", scenes, ours_method,
                                               {"HOG-CC", &hog_cc_scores, hog_setup.eval.threshold});
  verdicts.insert(verdicts.end(), cc_pair.begin(), cc_pair.end());
  rows.insert(rows.end(), breakdown_rows.begin(), breakdown_rows.end());

  // The disagreement sheet (Fig. 12): scenes where our decision on the person differs from HOG's.
  std::map<int64_t, double> ours_by_candidate;
  for (const auto& score : ours) ours_by_candidate[score.candidate] = score.score;
  std::vector<std::pair<int, std::string>> disagreements;
  for (size_t r = 0; r < test.rows.size(); ++r) {
    if (test.rows[r].cpc->label != 1) continue;
    const auto found = ours_by_candidate.find(test.rows[r].index);
    if (found == ours_by_candidate.end()) continue;
    const bool ours_human = found->second >= setup.eval.threshold;
    int differ = 0;
    for (int k = 0; k < test.kinects; ++k)
      differ += (test.hog[r][k] >= hog_setup.eval.threshold) != ours_human;
    if (differ > 0)
      disagreements.emplace_back(-differ - 10 * ours_human, test.rows[r].cpc->sample_id);
  }
  std::sort(disagreements.begin(), disagreements.end());
  std::set<std::string> sheet_samples;
  for (const auto& [rank, sample_id] : disagreements) {
    if (int(sheet_samples.size()) >= options.sheet_scenes) break;
    sheet_samples.insert(sample_id);
  }

  const std::string table =
      "# Table 2 — complex scenes (`" + scenes +
      "`: one person + clutter per scene)\n\n"
      "All methods score the same CPC candidates (label 1 the person, 0 each clutter object; "
      "background "
      "remnants left out). HOG: OpenCV's default people detector (w·x + ρ) on each Kinect's RGB "
      "crop of a "
      "candidate (PCL PersonClassifier geometry, border replicated); a Kinect that saw fewer "
      "than " +
      std::to_string(options.min_visible_points) +
      " points of a candidate gives no detection. PCL people: "
      "Munaro et al. 2012 (PCL 1.13) on each Kinect's organized cloud with the calibrated floor; a "
      "candidate "
      "takes the best confidence of the detections within " +
      Fixed3(options.match_distance_m) +
      " m of its centroid on the floor. SC = one Kinect (per Kinect and their mean, as the paper); "
      "CC = "
      "detected by at least one Kinect. Thresholds (max F1) chosen on `" +
      options.threshold_dataset + "` candidates (subject-disjoint from the scenes; at most " +
      std::to_string(options.threshold_max_frames) + " frames): HOG " +
      Fixed3(hog_setup.eval.threshold) + " (F " + Fixed3(hog_fit_f1) + " there), PCL people " +
      Fixed3(pcl_setup.eval.threshold) + " (F " + Fixed3(pcl_fit_f1) +
      "). Ours, ESF and VFH: SVM probability >= " + Fixed3(setup.eval.threshold) +
      "; C, γ of ours: " + grid.Describe() + ".\n\n"
      "| method | paper P / R / F | ours P / R / F | ours AUC |\n|---|---|---|---|\n" +
      PaperRow("ours (cylhon)", "0.99 / 0.86 / 0.92", &ours_row) +
      PaperRow("HOG-SC (mean of Kinects)", "0.93 / 0.22 / 0.36", &hog_sc_mean) +
      PaperRow("HOG-CC", "0.91 / 0.51 / 0.66", &hog_cc) +
      PaperRow("PCL-people-SC (mean)", "—", &pcl_sc_mean) +
      PaperRow("PCL-people-CC", "—", &pcl_cc) + PaperRow("ESF", "—", &global_rows["ESF"]) +
      PaperRow("VFH", "—", &global_rows["VFH"]) +
      "\nThe paper's HOG rows are Munaro et al.'s HOG; ours are OpenCV's HOG on the same crop "
      "geometry and "
      "PCL's own implementation (PCL-people). Every row (per Kinect, 95 % bootstrap intervals, "
      "person-level "
      "PCL counts) is in metrics.csv; ROC curves in roc.png; scenes where the methods disagree in "
      "sheet.png "
      "(green: true detection, red: false).\n\n" +
      MetricsMarkdown(rows) + "\n" + VerdictsMarkdown(verdicts, setup) +
      "\nHOG-SC is compared Kinect by Kinect (the paper's HOG-SC row is their mean, which is not "
      "one method's scores to pair).\n\n" +
      BreakdownMarkdown(rows,
                        {{"cylhon", scenes, "paper-table1", "ours"},
                         {"HOG-CC", scenes, "any kinect", "HOG-CC"}},
                        labels);
  WriteResults(context, setup, rows, curves, table, "Table 2 — complex scenes (" + scenes + ")");
  WriteVerdicts(context, setup, verdicts);
  // run.ini has the shared sections; the baselines' own settings and chosen thresholds go beside
  // it.
  WriteTextFileAtomically(
      context.out_dir + "/baselines.ini",
      "# table2: the [baselines] options and the thresholds chosen on `" +
          options.threshold_dataset + "`\n[baselines]\n" +
          BaselineOptionsBinding().Format(options) + "# pcl_svm_path used: " +
          SourceRelative(pcl_options.svm_path) + ", content hash " +
          Hex64(StableFileHash(pcl_options.svm_path)) + "\n# hog_threshold = " + std::to_string(hog_setup.eval.threshold) +
          "\n# pcl_people_threshold = " + std::to_string(pcl_setup.eval.threshold) + "\n");

  if (sheet_samples.empty()) {
    spdlog::info("table2: no scene where the methods disagree; no sheet.png");
    return;
  }
  std::map<std::string, std::vector<RgbImage>> images;
  CandidateSet sheet_set;
  sheet_set.attributes = scene_set.attributes;
  for (const Candidate& candidate : scene_set.candidates) {
    if (sheet_samples.count(candidate.sample_id)) sheet_set.candidates.push_back(candidate);
  }
  const BaselineScores sheet =
      ScoreBaselines(sheet_set, scene_recording, scenes + " (sheet)", options, detector, setup.seed,
                     1 << 30, sheet_samples, &images);
  std::map<std::pair<std::string, std::string>, double> ours_by_key;  // (sample, subject) -> score
  for (const auto& score : ours) ours_by_key[{score.sample_id, score.subject}] = score.score;
  std::vector<std::vector<SheetPanel>> sheet_rows;
  for (const std::string& sample_id : sheet_samples) {
    const auto& frame_images = images[sample_id];
    if (int(frame_images.size()) < sheet.kinects) continue;
    std::vector<SheetPanel> panels(sheet.kinects + 1);
    panels[0].image = frame_images[0];
    panels[0].caption = "our method (kinect1) " + sample_id;
    for (int k = 0; k < sheet.kinects; ++k) {
      panels[k + 1].image = frame_images[k];
      panels[k + 1].caption = "HOG-SC cam" + std::to_string(k + 1);
    }
    for (size_t r = 0; r < sheet.rows.size(); ++r) {
      const Candidate& cpc = *sheet.rows[r].cpc;
      if (cpc.sample_id != sample_id || (cpc.label != 0 && cpc.label != 1)) continue;
      const auto box_of = [&](int k) {
        return sheet.boxes.at(std::to_string(r) + "/" + std::to_string(k));
      };
      const auto found = ours_by_key.find({sample_id, cpc.subject});
      // Ours decides on the CPC: its box is drawn on Kinect 1's image even where that Kinect saw
      // little.
      if (found != ours_by_key.end() && found->second >= setup.eval.threshold &&
          box_of(0).width > 0) {
        panels[0].boxes.push_back({box_of(0), cpc.label == 1});
      }
      for (int k = 0; k < sheet.kinects; ++k) {
        if (sheet.hog[r][k] >= hog_setup.eval.threshold)
          panels[k + 1].boxes.push_back({box_of(k), cpc.label == 1});
      }
    }
    sheet_rows.push_back(panels);
  }
  if (!sheet_rows.empty()) WriteSheetPng(context.out_dir + "/sheet.png", sheet_rows);
}

}  // namespace cylhon
