// A sweep's results from its cached scores: metrics.csv, table.md with the finding, plot.png.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "classify/candidate_scores.h"
#include "classify/scores_store.h"
#include "core/atomic_file.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/version.h"
#include "eval/eval_options.h"
#include "eval/metrics.h"
#include "eval/result_writers.h"
#include "sweep/stage_graph.h"

#ifndef CYLHON_SOURCE_DIR
#define CYLHON_SOURCE_DIR "."
#endif

namespace cylhon {
namespace {

namespace fs = std::filesystem;
using namespace sweep_detail;

struct Measured {
  size_t point = 0;
  std::string method;  // "CPC", ...
  std::string split;
  ClassificationSummary summary;
  int humans = 0, objects = 0;
};

std::string Fixed(double value) {
  if (std::isnan(value)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", value);
  return text;
}

std::string WithInterval(const Interval& interval) {
  return Fixed(interval.value) + " [" + Fixed(interval.low) + ", " + Fixed(interval.high) + "]";
}

std::vector<CandidateScore> MethodScores(const std::string& method,
                                         const std::vector<CandidateScore>& scores) {
  std::vector<CandidateScore> chosen;
  for (const CandidateScore& score : scores) {
    // cpc, esf, vfh: the complete point clouds' rows; spc, max-spc: the single views'.
    if ((ViewsOfMethod(method) != "single") == (score.view < 0)) chosen.push_back(score);
  }
  return method == "max-spc" ? MaxOverViews(chosen) : chosen;
}

std::vector<Measured> Measure(const SweepPlan& plan) {
  std::vector<Measured> measured;
  for (size_t point = 0; point < plan.points.size(); ++point) {
    const std::vector<Node> nodes = PointNodes(plan, point);
    std::map<std::string, std::vector<CandidateScore>> scores_of;  // per evaluate node: spc and
                                                                    // max-spc read one file once
    for (const std::string& method : plan.methods) {
      for (size_t d = 1; d < plan.datasets.size(); ++d) {
        const SweepDataset& dataset = plan.datasets[d];
        const Node& node = EvaluateNode(plan, nodes, ViewsOfMethod(method), dataset.name);
        if (!NodeDone(node)) {
          throw Error(node.dir + ": sweep point " + std::to_string(point + 1) + " (" +
                      plan.PointLabel(point) + ") is not evaluated on " + dataset.name +
                      " (run the shards, or cylhon sweep without --shard, first)");
        }
        const EvalOptions eval = EvalOptionsBinding().Parse(plan.PointConfig(point, dataset));
        std::vector<double> values;
        std::vector<bool> is_human;
        auto scores = scores_of.find(node.dir);
        if (scores == scores_of.end())
          scores = scores_of.emplace(node.dir, ReadScores(node.Output()).scores).first;
        for (const CandidateScore& score : MethodScores(method, scores->second)) {
          if (score.label != 0 && score.label != 1) continue;
          values.push_back(score.score);
          is_human.push_back(score.label == 1);
        }
        Measured row;
        row.point = point;
        row.method = MethodLabel(method);
        row.split = dataset.name;
        row.summary = SummariseClassification(
            values, is_human, eval.threshold, eval.bootstrap_replicates,
            SeedFor(plan.seed, "sweep|" + row.method + "|" + row.split + "|" + plan.PointLabel(point)),
            eval.interval_level);
        row.humans = static_cast<int>(std::count(is_human.begin(), is_human.end(), true));
        row.objects = static_cast<int>(is_human.size()) - row.humans;
        measured.push_back(row);
      }
    }
  }
  return measured;
}

// The values of the axes that do not move with the first axis, as "(a = x, b = y)" ("" for none).
std::string OtherAxes(const SweepPlan& plan, size_t point) {
  std::string text;
  for (size_t i = 1; i < plan.axes.size(); ++i) {
    if (plan.group[i] != plan.group[0])
      text += (text.empty() ? " (" : ", ") + plan.axes[i].Name() + " = " + plan.points[point][i];
  }
  return text.empty() ? "" : text + ")";
}

// One sentence per method, first test set and setting of the other axes (at most kMaxLines per
// method): how F and the AUC move along the first axis, with the intervals, and whether the two
// ends' F intervals overlap.
std::string Findings(const SweepPlan& plan, const std::vector<Measured>& measured) {
  constexpr size_t kMaxLines = 6;
  if (plan.axes.empty()) return "";
  const SweepAxis& axis = plan.axes.front();
  const std::string split = plan.datasets[1].name;
  std::string text;
  for (const std::string& method : plan.methods) {
    std::vector<std::string> settings;  // the other axes' values, in the order first seen
    std::map<std::string, std::vector<const Measured*>> lines;
    for (const Measured& row : measured) {
      if (row.method != MethodLabel(method) || row.split != split) continue;
      const std::string setting = OtherAxes(plan, row.point);
      if (!lines.count(setting)) settings.push_back(setting);
      lines[setting].push_back(&row);
    }
    for (size_t k = 0; k < settings.size() && k < kMaxLines; ++k) {
      const std::vector<const Measured*>& line = lines[settings[k]];
      if (line.size() < 2) continue;
      const Measured& first = *line.front();
      const Measured& last = *line.back();
      const auto by_f = [](const Measured* a, const Measured* b) {
        return a->summary.f1.value < b->summary.f1.value;
      };
      const Measured* lowest = *std::min_element(line.begin(), line.end(), by_f);
      const Measured* highest = *std::max_element(line.begin(), line.end(), by_f);
      const bool overlap = first.summary.f1.low <= last.summary.f1.high &&
                           last.summary.f1.low <= first.summary.f1.high;
      const auto value_of = [&](const Measured* row) { return plan.points[row->point][0]; };
      text += MethodLabel(method) + "'s F on " + split + settings[k] + " goes from " +
              WithInterval(first.summary.f1) + " at " + axis.Name() + " = " + value_of(&first) +
              " to " + WithInterval(last.summary.f1) + " at " + value_of(&last) + " (highest " +
              Fixed(highest->summary.f1.value) + " at " + value_of(highest) + ", lowest " +
              Fixed(lowest->summary.f1.value) + " at " + value_of(lowest) + "; AUC " +
              WithInterval(first.summary.auc) + " to " + WithInterval(last.summary.auc) + "): " +
              (overlap ? "the two ends' F intervals overlap, so this test set cannot tell them apart."
                       : "the two ends' F intervals do not overlap.") +
              "\n\n";
    }
  }
  return text;
}

std::string TableMarkdown(const SweepPlan& plan, const std::vector<Measured>& measured) {
  const std::string title =
      plan.options.title.empty() ? "Sweep " + plan.source : plan.options.title;
  std::string text = "# " + title + "\n\n" + Findings(plan, measured);
  text += "Axes:";
  for (size_t a = 0; a < plan.axes.size(); ++a) {
    const SweepAxis& axis = plan.axes[a];
    text += " " + axis.Name() + " =";
    for (size_t i = 0; i < axis.values.size(); ++i) text += (i ? ", " : " ") + axis.values[i];
    for (size_t b = 0; b < a; ++b) {
      if (plan.group[b] == plan.group[a]) {
        text += " (with " + plan.axes[b].Name() + ")";
        break;
      }
    }
    text += ";";
  }
  text += " " + std::to_string(plan.points.size()) + " points;";
  text += " trained on " + plan.datasets[0].name + (plan.options.simulator_axes_on ==
                                                            SimulatorAxesOn::kTest
                                                        ? " (simulator axes leave it unchanged)"
                                                        : "") +
          ", tested on";
  for (size_t d = 1; d < plan.datasets.size(); ++d) text += (d > 1 ? ", " : " ") + plan.datasets[d].name;
  text += ". Intervals: bootstrap percentile ([eval]). Config: " + plan.source +
          "; every number in metrics.csv, the curves in plot.png, each stage's measured wall time "
          "per point in cost.csv.\n\n";
  text += "| point |";
  for (const SweepAxis& axis : plan.axes) text += " " + axis.Name() + " |";
  text += " method | test set | F [interval] | AUC [interval] | precision | recall | humans | objects |\n|---|";
  for (size_t i = 0; i < plan.axes.size(); ++i) text += "---|";
  text += "---|---|---|---|---|---|---|---|\n";
  for (const Measured& row : measured) {
    text += "| " + std::to_string(row.point + 1) + " |";
    for (size_t i = 0; i < plan.axes.size(); ++i) text += " " + plan.points[row.point][i] + " |";
    text += " " + row.method + " | " + row.split + " | " + WithInterval(row.summary.f1) + " | " +
            WithInterval(row.summary.auc) + " | " + Fixed(row.summary.precision.value) + " | " +
            Fixed(row.summary.recall.value) + " | " + std::to_string(row.humans) + " | " +
            std::to_string(row.objects) + " |\n";
  }
  return text;
}

// One shell word: in single quotes, each single quote of the text as '\''.
std::string ShellWord(const std::string& text) {
  std::string word = "'";
  for (char c : text) word += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return word + "'";
}

void Plot(const SweepPlan& plan, const std::string& dir, const std::string& title) {
  const std::string script = std::string(CYLHON_SOURCE_DIR) + "/scripts/plot_sweep.py";
  // matplotlib picks the format from the name: the temporary name keeps ".png".
  const std::string temp_png = dir + "/plot.tmp." + std::to_string(::getpid()) + ".png";
  std::string command = "/usr/bin/python3 " + ShellWord(script) + " " +
                        ShellWord(dir + "/metrics.csv") + " " + ShellWord(temp_png) + " " +
                        ShellWord(title);
  // An axis moving with others (zip) is passed as "name=group": the script keeps their lines together.
  for (size_t i = 0; i < plan.axes.size(); ++i)
    command += " " + ShellWord(plan.axes[i].Name() + "=" + std::to_string(plan.group[i]));
  if (std::system(command.c_str()) != 0) {
    std::remove(temp_png.c_str());
    throw Error(dir + "/plot.png: plotting failed (" + command + ")");
  }
  std::error_code error;
  fs::rename(temp_png, dir + "/plot.png", error);
  if (error) throw Error(dir + "/plot.png: cannot move the finished plot into place: " + error.message());
}

// cost.csv: per point and stage, the wall seconds its nodes took when they ran (seconds.txt), summed
// over the point's datasets; a node shared with an earlier point counts for each point using it.
// Measured on whatever machine ran the node, so kept out of metrics.csv and table.md.
std::string CostCsv(const SweepPlan& plan) {
  std::string text = "point,setting,stage,nodes,seconds\n";
  for (size_t point = 0; point < plan.points.size(); ++point) {
    std::map<std::string, std::pair<int, double>> per_stage;
    for (const Node& node : PointNodes(plan, point)) {
      if (!node.adopted.empty()) continue;  // recorded candidates: made elsewhere, not timed here
      double seconds = NAN;
      try {
        seconds = std::stod(ReadTextFile(node.dir + "/seconds.txt"));
      } catch (const std::exception&) {
      }
      auto& [nodes, total] = per_stage[node.stage];
      ++nodes;
      total += seconds;
    }
    for (const auto& stage : GraphStages()) {
      const auto it = per_stage.find(stage.name);
      if (it == per_stage.end()) continue;
      char seconds[32];
      std::snprintf(seconds, sizeof(seconds), "%.2f", it->second.second);
      text += std::to_string(point + 1) + ",\"" + plan.PointLabel(point) + "\"," + stage.name + "," +
              std::to_string(it->second.first) + "," + seconds + "\n";
    }
  }
  return text;
}

}  // namespace

void WriteSweepResults(const SweepPlan& plan, const std::string& out_dir) {
  const std::vector<Measured> measured = Measure(plan);
  std::vector<MetricsRow> rows;
  for (const Measured& row : measured) {
    MetricsRow metrics = MakeMetricsRow(row.method, row.split, plan.PointLabel(row.point), row.summary);
    metrics.Add("point", static_cast<double>(row.point + 1));
    for (size_t i = 0; i < plan.axes.size(); ++i)
      metrics.Add(plan.axes[i].Name(), plan.points[row.point][i]);
    metrics.Add("humans", static_cast<double>(row.humans));
    metrics.Add("objects", static_cast<double>(row.objects));
    rows.push_back(metrics);
  }
  fs::create_directories(out_dir);
  WriteMetricsCsv(out_dir + "/metrics.csv", rows);
  WriteTextFileAtomically(out_dir + "/table.md", TableMarkdown(plan, measured));
  WriteTextFileAtomically(out_dir + "/cost.csv", CostCsv(plan));
  std::string run_ini = "# cylhon sweep: the effective configuration (" + plan.source + ")\n" +
                        plan.config_text;
  WriteTextFileAtomically(out_dir + "/run.ini", run_ini);
  WriteTextFileAtomically(out_dir + "/commit.txt",
                          std::string("cylhon ") + Version() + " commit " + GitCommit() + "\n");
  if (plan.options.plot && !plan.axes.empty()) {
    Plot(plan, out_dir, plan.options.title.empty() ? "Sweep " + plan.source : plan.options.title);
  }
  spdlog::info("sweep: {} rows -> {}/metrics.csv, table.md{}", rows.size(), out_dir,
               plan.options.plot && !plan.axes.empty() ? ", plot.png" : "");
}

}  // namespace cylhon
