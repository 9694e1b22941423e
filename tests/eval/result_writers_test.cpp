#include "eval/result_writers.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"

namespace cylhon {
namespace {

TEST(MetricsCsv, FixedColumnsThenOptionalOnesInFirstSeenOrder) {
  MetricsRow plain{"cylhon", "test_hard", "radius_m=0.5", 0.97, 0.96, 0.965, 0.99, {}};
  MetricsRow oriented{"cylhon", "test_easy", "hypotheses=4", 1.0, 1.0, 1.0, 1.0, {}};
  OrientationSummary orientation;
  orientation.hypotheses = 4;
  orientation.correct = 0.9;
  orientation.off90 = 0.02;
  orientation.off180 = 0.08;
  orientation.mean_abs_err_deg = 16.2;
  AddOrientationColumns(orientation, &oriented);
  oriented.Add("note", "a, b");

  const std::string csv = MetricsCsv({plain, oriented});
  EXPECT_EQ(csv,
            "method,split,setting,precision,recall,f1,auc,hypotheses,correct,off90,off180,"
            "mean_abs_err_deg,note\n"
            "cylhon,test_hard,radius_m=0.5,0.97,0.96,0.965,0.99,,,,,,\n"
            "cylhon,test_easy,hypotheses=4,1,1,1,1,4,0.9,0.02,0.08,16.2,\"a, b\"\n");
}

TEST(MetricsCsv, SummaryRowCarriesIntervals) {
  const ClassificationSummary summary = SummariseClassification(
      {0.9, 0.8, 0.3, 0.6, 0.1}, {true, true, true, false, false}, 0.5, 50, 1);
  const MetricsRow row = MakeMetricsRow("CPC", "test_hard", "", summary);
  EXPECT_DOUBLE_EQ(row.f1, summary.confusion.F1());
  const std::string csv = MetricsCsv({row});
  EXPECT_NE(csv.find("f1_low"), std::string::npos);
  EXPECT_NE(csv.find("auc_high"), std::string::npos);
}

TEST(RocCsv, WritesAtomicallyOneLinePerPoint) {
  const std::string folder = testing::TempDir() + "/cylhon_roc_csv";
  std::filesystem::remove_all(folder);
  const std::string path = folder + "/roc.csv";
  LabelledRoc curve{"SPC", "test_hard", "kinect1",
                    RocCurve({0.9, 0.4, 0.4, 0.1}, {true, true, false, false})};
  WriteRocCsv(path, {curve});
  const std::string text = ReadTextFile(path);
  EXPECT_EQ(text,
            "method,split,setting,threshold,fpr,tpr\n"
            "SPC,test_hard,kinect1,inf,0,0\n"
            "SPC,test_hard,kinect1,0.9,0,0.5\n"
            "SPC,test_hard,kinect1,0.4,0.5,1\n"
            "SPC,test_hard,kinect1,0.1,1,1\n");
  // Only the final file is left behind.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  WriteMetricsCsv(folder + "/metrics.csv", {});
  EXPECT_EQ(ReadTextFile(folder + "/metrics.csv"),
            "method,split,setting,precision,recall,f1,auc\n");
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace cylhon
