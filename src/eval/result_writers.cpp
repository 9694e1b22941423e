#include "eval/result_writers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "core/atomic_file.h"

namespace cylhon {
namespace {

// Shortest text that reads back to the same double ("nan" and "inf" spelt so).
std::string NumberText(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string JoinLine(const std::vector<std::string>& fields) {
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    line += CsvField(fields[i]);
  }
  return line + "\n";
}

}  // namespace

MetricsRow& MetricsRow::Add(const std::string& column, double value) {
  extra.emplace_back(column, NumberText(value));
  return *this;
}

MetricsRow& MetricsRow::Add(const std::string& column, const std::string& value) {
  extra.emplace_back(column, value);
  return *this;
}

MetricsRow MakeMetricsRow(const std::string& method, const std::string& split,
                          const std::string& setting, const ClassificationSummary& summary) {
  MetricsRow row;
  row.method = method;
  row.split = split;
  row.setting = setting;
  row.precision = summary.precision.value;
  row.recall = summary.recall.value;
  row.f1 = summary.f1.value;
  row.auc = summary.auc.value;
  const std::pair<const char*, const Interval*> intervals[] = {{"precision", &summary.precision},
                                                               {"recall", &summary.recall},
                                                               {"f1", &summary.f1},
                                                               {"auc", &summary.auc}};
  for (const auto& [name, interval] : intervals) {
    row.Add(std::string(name) + "_low", interval->low);
    row.Add(std::string(name) + "_high", interval->high);
  }
  row.Add("tp", static_cast<double>(summary.confusion.true_positives));
  row.Add("fp", static_cast<double>(summary.confusion.false_positives));
  row.Add("tn", static_cast<double>(summary.confusion.true_negatives));
  row.Add("fn", static_cast<double>(summary.confusion.false_negatives));
  return row;
}

void AddOrientationColumns(const OrientationSummary& orientation, MetricsRow* row) {
  row->Add("hypotheses", static_cast<double>(orientation.hypotheses));
  row->Add("correct", orientation.correct);
  row->Add("off90", orientation.off90);
  row->Add("off180", orientation.off180);
  row->Add("mean_abs_err_deg", orientation.mean_abs_err_deg);
}

std::string MetricsCsv(const std::vector<MetricsRow>& rows) {
  std::vector<std::string> header = {"method", "split", "setting", "precision",
                                     "recall", "f1",    "auc"};
  const size_t fixed = header.size();
  for (const MetricsRow& row : rows) {
    for (const auto& [column, value] : row.extra) {
      if (std::find(header.begin() + fixed, header.end(), column) == header.end()) {
        header.push_back(column);
      }
    }
  }
  std::string text = JoinLine(header);
  for (const MetricsRow& row : rows) {
    std::vector<std::string> fields = {row.method,
                                       row.split,
                                       row.setting,
                                       NumberText(row.precision),
                                       NumberText(row.recall),
                                       NumberText(row.f1),
                                       NumberText(row.auc)};
    std::map<std::string, std::string> extra(row.extra.begin(), row.extra.end());
    for (size_t column = fixed; column < header.size(); ++column) {
      const auto found = extra.find(header[column]);
      fields.push_back(found == extra.end() ? "" : found->second);
    }
    text += JoinLine(fields);
  }
  return text;
}

void WriteMetricsCsv(const std::string& path, const std::vector<MetricsRow>& rows) {
  WriteTextFileAtomically(path, MetricsCsv(rows));
}

std::string RocCsv(const std::vector<LabelledRoc>& curves) {
  std::string text = "method,split,setting,threshold,fpr,tpr\n";
  for (const LabelledRoc& curve : curves) {
    for (const RocPoint& point : curve.points) {
      text +=
          JoinLine({curve.method, curve.split, curve.setting, NumberText(point.threshold),
                    NumberText(point.false_positive_rate), NumberText(point.true_positive_rate)});
    }
  }
  return text;
}

void WriteRocCsv(const std::string& path, const std::vector<LabelledRoc>& curves) {
  WriteTextFileAtomically(path, RocCsv(curves));
}

}  // namespace cylhon
