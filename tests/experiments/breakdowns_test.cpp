// Breakdowns from a recording's labels.csv: a recording with the pose / visible_fraction columns
// gives one row per group with its people and every object; one made before them gives no
// breakdown and a line saying so.
#include "experiments/breakdowns.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "support/temp_dir.h"

namespace cylhon {
namespace {

void WriteText(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
}

CandidateScore Score(const std::string& sample, const std::string& subject, int label,
                     double score) {
  CandidateScore out;
  out.sample_id = sample;
  out.subject = subject;
  out.label = label;
  out.score = score;
  return out;
}

std::string Column(const MetricsRow& row, const std::string& name) {
  for (const auto& [column, value] : row.extra)
    if (column == name) return value;
  return "";
}

TEST(Breakdowns, GroupsFromLabelsPeoplePlusEveryObject) {
  testing::TempDir dir("breakdowns");
  ExperimentSetup setup;
  setup.eval.bootstrap_replicates = 20;
  setup.experiment.work_dir = dir.File("work");
  WriteText(dir.File("work/recordings/new/labels.csv"),
            "session,frame,class,subject,frontal_deg,split,x_m,y_m,radius_m,height_m,pose,"
            "visible_fraction,nearest_object_m\n"
            "s,0,human,p0,0,t,0,0,0.3,1.7,walking,0.95,inf\n"
            "s,1,human,p1,0,t,0,0,0.3,1.7,bvh-sit01,0.5,0.3\n"
            "s,2,human,p2,0,t,0,0,0.3,1.7,bvh-wave,0.55,0.3\n"
            "s,3,object,box,nan,t,0,0,0.3,1.0,,nan,nan\n");
  const DifficultyLabels labels = ReadDifficultyLabels(setup.experiment, "new");
  EXPECT_TRUE(labels.has_pose);
  EXPECT_TRUE(labels.has_visibility);
  EXPECT_EQ(labels.Missing(), "");
  const std::vector<CandidateScore> scores = {
      Score("s/0", "p0", 1, 0.9),  Score("s/1", "p1", 1, 0.4),    Score("s/2", "p2", 1, 0.8),
      Score("s/3", "box", 0, 0.3), Score("s/4", "chair", 0, 0.6), Score("s/5", "", -1, 0.9)};
  const auto rows = BreakdownRows(setup, scores, labels, "cylhon", "new", "radius_m=0.5");
  std::map<std::string, std::pair<std::string, std::string>> found;  // group -> (people, objects)
  for (const MetricsRow& row : rows) {
    EXPECT_EQ(row.setting, "radius_m=0.5");
    found[Column(row, "breakdown") + "=" + Column(row, "group")] = {Column(row, "people"),
                                                                    Column(row, "objects")};
  }
  using P = std::pair<std::string, std::string>;
  EXPECT_EQ(found, (std::map<std::string, P>{{"pose=bvh", P{"2", "2"}},
                                             {"pose=walking", P{"1", "2"}},
                                             {"visibility=0.4-0.6", P{"2", "2"}},
                                             {"visibility=>=0.9", P{"1", "2"}}}));
  const std::string table =
      BreakdownMarkdown(rows, {{"cylhon", "new", "radius_m=0.5", "new"}}, {labels});
  EXPECT_NE(table.find("| pose | bvh | 2 |"), std::string::npos) << table;
}

TEST(Breakdowns, OldRecordingsAreSkippedWithALine) {
  testing::TempDir dir("breakdowns_old");
  ExperimentOptions options;
  options.work_dir = dir.File("work");
  WriteText(dir.File("work/recordings/old/labels.csv"),
            "session,frame,class,subject,frontal_deg,split,x_m,y_m,radius_m,height_m\n"
            "s,0,human,p0,0,t,0,0,0.3,1.7\n");
  const DifficultyLabels old = ReadDifficultyLabels(options, "old");
  EXPECT_FALSE(old.has_pose);
  EXPECT_FALSE(old.has_visibility);
  EXPECT_NE(old.Missing().find("no pose / visible_fraction columns"), std::string::npos);
  const DifficultyLabels none = ReadDifficultyLabels(options, "absent");
  EXPECT_NE(none.Missing().find("no labels.csv"), std::string::npos);
  ExperimentSetup setup;
  setup.eval.bootstrap_replicates = 0;
  EXPECT_TRUE(BreakdownRows(setup, {Score("s/0", "p0", 1, 0.9)}, old, "m", "old", "x").empty());
  const std::string table = BreakdownMarkdown({}, {{"m", "old", "x", "old"}}, {old, none});
  EXPECT_NE(table.find("- " + old.Missing()), std::string::npos) << table;
  EXPECT_NE(table.find("- " + none.Missing()), std::string::npos) << table;
}

}  // namespace
}  // namespace cylhon
