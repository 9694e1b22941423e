#include "experiments/breakdowns.h"

#include <filesystem>

#include "core/log.h"
#include "eval/breakdown.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

std::string Extra(const MetricsRow& row, const std::string& column) {
  for (const auto& [name, value] : row.extra)
    if (name == column) return value;
  return "";
}

std::string LabelsPath(const ExperimentOptions& options, const std::string& dataset) {
  const std::string candidates = options.work_dir + "/candidates/" + dataset + ".h5";
  if (fs::is_regular_file(candidates)) {
    const StoreAttributes attributes = ReadStoreAttributes(candidates);
    const auto found = attributes.find("source_recording");
    if (found != attributes.end() && fs::is_regular_file(found->second + "/labels.csv"))
      return found->second + "/labels.csv";
  }
  const std::string fallback = options.work_dir + "/recordings/" + dataset + "/labels.csv";
  return fs::is_regular_file(fallback) ? fallback : "";
}

}  // namespace

std::string DifficultyLabels::Missing() const {
  if (source.empty())
    return dataset + ": no labels.csv (no recording beside the candidates): no breakdown";
  if (!has_pose && !has_visibility)
    return dataset + ": " + source +
           " has no pose / visible_fraction columns (a recording made before them): no breakdown";
  if (!has_pose) return dataset + ": " + source + " has no pose column: no pose breakdown";
  if (!has_visibility)
    return dataset + ": " + source + " has no measured visible_fraction: no visibility breakdown";
  return "";
}

DifficultyLabels ReadDifficultyLabels(const ExperimentOptions& options,
                                      const std::string& dataset) {
  DifficultyLabels labels;
  labels.dataset = dataset;
  labels.source = LabelsPath(options, dataset);
  if (labels.source.empty()) return labels;
  for (const FrameLabel& label : ReadLabels(labels.source)) {
    if (label.label_class != "human") continue;
    labels.has_pose |= !label.pose.empty();
    labels.has_visibility |= !std::isnan(label.visible_fraction);
    labels.people[{label.SampleId(), label.subject}] = label;
  }
  if (!labels.Missing().empty()) spdlog::info("breakdowns: {}", labels.Missing());
  return labels;
}

std::vector<MetricsRow> BreakdownRows(const ExperimentSetup& setup,
                                      const std::vector<CandidateScore>& scores,
                                      const DifficultyLabels& labels, const std::string& method,
                                      const std::string& split, const std::string& setting) {
  std::vector<const CandidateScore*> labelled;
  std::vector<ItemDifficulty> items;
  for (const CandidateScore& score : scores) {
    if (score.label != 0 && score.label != 1) continue;
    labelled.push_back(&score);
    ItemDifficulty item;
    item.is_human = score.label == 1;
    if (item.is_human) {
      const auto found = labels.people.find({score.sample_id, score.subject});
      if (found != labels.people.end()) {
        item.pose = found->second.pose;
        item.visible_fraction = found->second.visible_fraction;
      }
    }
    items.push_back(item);
  }
  std::vector<MetricsRow> rows;
  for (const auto& [dimension, present] :
       {std::make_pair(std::string("pose"), labels.has_pose),
        std::make_pair(std::string("visibility"), labels.has_visibility)}) {
    if (!present) continue;
    for (const BreakdownSubset& subset : BreakdownSubsets(items, dimension)) {
      std::vector<CandidateScore> chosen;
      for (size_t i : subset.items) chosen.push_back(*labelled[i]);
      // Its own bootstrap seed (Summarise seeds from method, split and setting).
      MetricsRow row =
          Summarise(setup, chosen, method, split, setting + "|" + dimension + "=" + subset.group);
      row.setting = setting;
      row.Add("breakdown", dimension);
      row.Add("group", subset.group);
      row.Add("people", static_cast<double>(subset.people));
      rows.push_back(row);
    }
  }
  return rows;
}

std::string BreakdownMarkdown(const std::vector<MetricsRow>& rows,
                              const std::vector<BreakdownColumn>& columns,
                              const std::vector<DifficultyLabels>& labels) {
  // (breakdown, group) in first-seen order -> per column the row.
  std::vector<std::pair<std::string, std::string>> keys;
  std::map<std::pair<std::string, std::string>, std::vector<const MetricsRow*>> cells;
  for (const MetricsRow& row : rows) {
    const std::string breakdown = Extra(row, "breakdown");
    if (breakdown.empty()) continue;
    for (size_t c = 0; c < columns.size(); ++c) {
      const BreakdownColumn& column = columns[c];
      if (row.method != column.method || row.split != column.split || row.setting != column.setting)
        continue;
      const auto key = std::make_pair(breakdown, Extra(row, "group"));
      auto [found, inserted] = cells.emplace(key, std::vector<const MetricsRow*>(columns.size()));
      if (inserted) keys.push_back(key);
      found->second[c] = &row;
    }
  }
  std::string notes;
  for (const DifficultyLabels& label : labels)
    if (!label.Missing().empty()) notes += "- " + label.Missing() + "\n";
  std::string text =
      "## Breakdown by pose family and visibility\n\n"
      "Each subset is the people of one group plus all negatives (so precision and AUC are against "
      "every object); people = persons in the subset. Visibility bins of labels.csv "
      "`visible_fraction`: <0.4, 0.4-0.6, 0.6-0.8, 0.8-0.9, >=0.9 (lower bounds inclusive); pose "
      "families from labels.csv `pose`, every BVH pose counted as one family `bvh`. All "
      "settings, with P, R and intervals, are in metrics.csv (columns breakdown, group, "
      "people). A subset's precision, hence its F, sets every false positive against fewer people "
      "than the whole set does, so it is below the whole set's: compare groups with each other "
      "(recall and AUC say which people are hard).\n\n";
  if (keys.empty()) return text + (notes.empty() ? "No breakdown rows.\n" : notes);
  text += "| breakdown | group |";
  std::string rule = "|---|---|";
  for (const BreakdownColumn& column : columns) {
    text += " " + column.title + " people | F | AUC |";
    rule += "---|---|---|";
  }
  text += "\n" + rule + "\n";
  for (const auto& key : keys) {
    text += "| " + key.first + " | " + key.second + " |";
    for (const MetricsRow* row : cells[key]) {
      text += row == nullptr ? " — | — | — |"
                             : " " + Extra(*row, "people") + " | " + Fixed3(row->f1) + " | " +
                                   Fixed3(row->auc) + " |";
    }
    text += "\n";
  }
  return text + (notes.empty() ? "" : "\n" + notes);
}

}  // namespace cylhon
