// Result files of DESIGN §4.5: metrics.csv (one row per method × split × setting) and ROC points.
// Both are written atomically (temporary name, then rename).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "eval/metrics.h"
#include "eval/orientation_metrics.h"

namespace cylhon {

/// \brief One row of metrics.csv: the fixed columns, then optional named columns.
struct MetricsRow {
  std::string method;   // "cylhon", "CPC", "Max-SPC", "SPC", ...
  std::string split;    // dataset split name, e.g. "test_hard"
  std::string setting;  // what varies in the sweep, e.g. "radius_m=0.5"
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  double auc = 0.0;
  std::vector<std::pair<std::string, std::string>> extra;  // optional columns, in order

  /// \brief Adds a numeric optional column.
  MetricsRow& Add(const std::string& column, double value);
  /// \brief Adds a text optional column.
  MetricsRow& Add(const std::string& column, const std::string& value);
};

/// \brief A row from a classification summary: point values, plus `<metric>_low`/`_high` columns
/// for the bootstrap intervals.
MetricsRow MakeMetricsRow(const std::string& method, const std::string& split,
                          const std::string& setting, const ClassificationSummary& summary);

/// \brief Adds the orientation columns of DESIGN §4.5: hypotheses, correct, off90, off180,
/// mean_abs_err_deg.
void AddOrientationColumns(const OrientationSummary& orientation, MetricsRow* row);

/// \brief The CSV text: header `method,split,setting,precision,recall,f1,auc` then the union of the
/// rows' optional columns in first-seen order (empty where a row lacks one). Text fields are quoted
/// when they hold a comma, quote or newline.
std::string MetricsCsv(const std::vector<MetricsRow>& rows);
/// \brief Writes MetricsCsv(rows) to `path` atomically.
void WriteMetricsCsv(const std::string& path, const std::vector<MetricsRow>& rows);

/// \brief One ROC curve, labelled for the plot script.
struct LabelledRoc {
  std::string method;
  std::string split;
  std::string setting;
  std::vector<RocPoint> points;
};

/// \brief `method,split,setting,threshold,fpr,tpr`, one line per point (threshold "inf" first).
std::string RocCsv(const std::vector<LabelledRoc>& curves);
/// \brief Writes RocCsv(curves) to `path` atomically.
void WriteRocCsv(const std::string& path, const std::vector<LabelledRoc>& curves);

}  // namespace cylhon
