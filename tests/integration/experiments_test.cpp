// The experiment layer end to end on small generated candidate stores: `cylhon experiment orientation`
// and `fig9` read candidates/<dataset>.h5, describe, train, score and write results/ as DESIGN §4.5.
// The clouds are generated shapes (a person-like body with a forward-facing feature, boxes), enough to
// check the plumbing and that a separable problem comes out separated; paper-scale runs are for
// `make reproduce`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <Eigen/Geometry>

#include "core/rng.h"
#include "experiments/pipeline.h"
#include "io/stores.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

constexpr double kPi = 3.14159265358979323846;

void AddPoint(Candidate* c, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double yaw, double x, double y) {
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d pw = rz * p + Eigen::Vector3d(x, y, 0);
  c->points_in_world.push_back(pw.cast<float>());
  c->normals_in_world.push_back((rz * n).normalized().cast<float>());
}

// A body: elliptic torso + legs (wide across y), a head, and feet + nose pointing forward (+x).
Candidate Person(Rng& rng, double yaw_deg, const std::string& subject, const std::string& sample) {
  Candidate c;
  std::uniform_real_distribution<double> u(0, 1);
  const double yaw = yaw_deg * kPi / 180, x = 0.2 * (u(rng) - 0.5), y = 0.2 * (u(rng) - 0.5);
  const double girth = 0.9 + 0.2 * u(rng);
  for (int i = 0; i < 3000; ++i) {
    const double t = 2 * kPi * u(rng), z = 0.1 + 1.45 * u(rng);
    const double a = 0.12 * girth, b = 0.22 * girth;
    AddPoint(&c, {a * std::cos(t), b * std::sin(t), z}, {std::cos(t) / a, std::sin(t) / b, 0}, yaw, x, y);
  }
  for (int i = 0; i < 800; ++i) {
    const double t = 2 * kPi * u(rng), p = kPi * u(rng);
    const Eigen::Vector3d n(std::sin(p) * std::cos(t), std::sin(p) * std::sin(t), std::cos(p));
    AddPoint(&c, Eigen::Vector3d(0, 0, 1.7) + 0.11 * n, n, yaw, x, y);
  }
  for (int i = 0; i < 600; ++i) {  // feet and nose: forward-facing surfaces
    const bool foot = i < 400;
    const Eigen::Vector3d p = foot ? Eigen::Vector3d(0.12 + 0.15 * u(rng), 0.2 * (u(rng) - 0.5), 0.08 * u(rng))
                                   : Eigen::Vector3d(0.11 + 0.04 * u(rng), 0.04 * (u(rng) - 0.5), 1.68 + 0.04 * u(rng));
    AddPoint(&c, p, foot ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(1, 0, 0), yaw, x, y);
  }
  c.view = -1;
  c.label = 1;
  c.subject = subject;
  c.sample_id = sample;
  c.frontal_deg = static_cast<float>(yaw_deg);
  return c;
}

Candidate Box(Rng& rng, const std::string& subject, const std::string& sample) {
  Candidate c;
  std::uniform_real_distribution<double> u(0, 1);
  const Eigen::Vector3d size(0.3 + 0.5 * u(rng), 0.3 + 0.5 * u(rng), 0.5 + 1.3 * u(rng));
  const double yaw = 2 * kPi * u(rng);
  for (int i = 0; i < 4000; ++i) {
    const int face = static_cast<int>(u(rng) * 5);  // 4 sides + top
    Eigen::Vector3d p(size.x() * (u(rng) - 0.5), size.y() * (u(rng) - 0.5), size.z() * u(rng)), n;
    if (face == 4) { p.z() = size.z(); n = {0, 0, 1}; }
    else {
      const int axis = face / 2;
      const double sign = face % 2 ? 1 : -1;
      p[axis] = sign * size[axis] / 2;
      n = Eigen::Vector3d::Zero();
      n[axis] = sign;
    }
    AddPoint(&c, p, n, yaw, 0, 0);
  }
  c.view = -1;
  c.label = 0;
  c.subject = subject;
  c.sample_id = sample;
  return c;
}

// Two "single Kinect views" of a candidate: every other point of it each (views 1 and 2).
void AddViews(const Candidate cpc, CandidateSet* set) {  // a copy: set grows
  for (int view = 1; view <= 2; ++view) {
    Candidate part = cpc;
    part.view = view;
    part.points_in_world.clear();
    part.normals_in_world.clear();
    for (size_t i = static_cast<size_t>(view - 1); i < cpc.points_in_world.size(); i += 2) {
      part.points_in_world.push_back(cpc.points_in_world[i]);
      part.normals_in_world.push_back(cpc.normals_in_world[i]);
    }
    set->candidates.push_back(part);
  }
}

CandidateSet MakeSet(uint64_t seed, int subjects, int per_subject, const std::string& prefix,
                     bool views = false) {
  CandidateSet set;
  Rng rng(seed);
  std::uniform_real_distribution<double> angle(0, 360);
  int frame = 0;
  for (int s = 0; s < subjects; ++s) {
    for (int k = 0; k < per_subject; ++k, ++frame) {
      set.candidates.push_back(Person(rng, angle(rng), prefix + "person" + std::to_string(s), "s/" + std::to_string(frame)));
      if (views) AddViews(set.candidates.back(), &set);
      set.candidates.push_back(Box(rng, prefix + "box" + std::to_string(s), "s/" + std::to_string(frame) + "b"));
      if (views) AddViews(set.candidates.back(), &set);
    }
  }
  return set;
}

// labels.csv of a MakeSet recording: its people, walking (even frames) or sitting (odd), visible
// 0.95 (frames < `frames` / 2) or 0.5; objects have no difficulty rows (breakdowns need none).
void WriteDifficultyLabels(const std::string& path, int subjects, int per_subject, const std::string& prefix) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream file(path);
  file << "session,frame,class,subject,frontal_deg,split,x_m,y_m,radius_m,height_m,pose,visible_fraction,"
          "nearest_object_m\n";
  const int frames = subjects * per_subject;
  for (int frame = 0; frame < frames; ++frame) {
    file << "s," << frame << ",human," << prefix << "person" << frame / per_subject << ",0,test,0,0,0.3,1.7,"
         << (frame % 2 == 0 ? "walking" : "sitting") << "," << (frame < frames / 2 ? 0.95 : 0.5) << ",inf\n";
  }
}

std::vector<std::vector<std::string>> CsvRows(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(file, line);) {
    std::stringstream fields(line);
    rows.emplace_back();
    for (std::string field; std::getline(fields, field, ',');) rows.back().push_back(field);
    if (!line.empty() && line.back() == ',') rows.back().push_back("");
  }
  return rows;
}

std::string Cylhon(const std::string& experiment) {
  return std::string(CYLHON_BINARY) + " experiment " + experiment;
}

TEST(Experiments, OrientationAndFig9WriteResultsFromGeneratedCandidates) {
  testing::TempDir dir("experiments");
  const std::string work = dir.File("work");
  WriteCandidates(work + "/candidates/train.h5", MakeSet(11, 8, 5, "train_"));
  WriteCandidates(work + "/candidates/test_hard.h5", MakeSet(12, 4, 5, "test_"));
  WriteDifficultyLabels(work + "/recordings/test_hard/labels.csv", 4, 5, "test_");
  const std::string common = " --quiet --set experiment.work_dir=" + work +
                             " --set experiment.test_datasets=test_hard --set eval.bootstrap_replicates=50"
                             " --set svm.c_grid=1,16 --set svm.gamma_grid=log2:-7:-7:1 --set svm.folds=2"
                             " --set experiment.orientation_hypotheses=4 --set experiment.radius_values=0.4,0.5";
  std::string output;
  ASSERT_EQ(testing::RunCommand(Cylhon("orientation") + common + " --out " + dir.File("results/orientation"), &output), 0) << output;
  ASSERT_EQ(testing::RunCommand(Cylhon("fig9") + common + " --out " + dir.File("results/fig9"), &output), 0) << output;
  for (const char* file : {"orientation/metrics.csv", "orientation/table.md", "orientation/run.ini", "orientation/commit.txt",
                           "fig9/metrics.csv", "fig9/roc.csv", "fig9/roc.png", "fig9/table.md"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.File(std::string("results/") + file))) << file;
  }
  std::ifstream metrics(dir.File("results/orientation/metrics.csv"));
  std::string header, row;
  std::getline(metrics, header);
  std::getline(metrics, row);
  EXPECT_EQ(header.rfind("method,split,setting,precision,recall,f1,auc", 0), 0u) << header;
  for (const char* column : {"hypotheses", "correct", "off90", "off180", "mean_abs_err_deg"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column;
  }
  // Columns: method,split,setting,precision,recall,f1,auc,... — the generated classes are separable.
  std::stringstream fields(row);
  std::vector<std::string> values;
  for (std::string field; std::getline(fields, field, ',');) values.push_back(field);
  ASSERT_GE(values.size(), 7u);
  EXPECT_GT(std::stod(values[6]), 0.95) << row;
  // Breakdowns: per pose family and visibility bin, the people of the group plus every
  // object; counts from labels.csv (20 people, 10 walking, 10 sitting, 10 at 0.95, 10 at 0.5).
  const auto fig9 = CsvRows(dir.File("results/fig9/metrics.csv"));
  ASSERT_FALSE(fig9.empty());
  const auto column = [&](const std::string& name) {
    return std::find(fig9[0].begin(), fig9[0].end(), name) - fig9[0].begin();
  };
  const size_t breakdown = column("breakdown"), group = column("group"), people = column("people"),
               objects = column("objects");
  ASSERT_LT(people, fig9[0].size());
  std::map<std::string, std::string> people_of;
  for (size_t r = 1; r < fig9.size(); ++r) {
    const auto& row = fig9[r];
    if (row.size() <= people || row[breakdown].empty() || row[2] != "radius_m=0.5") continue;
    people_of[row[breakdown] + "=" + row[group]] = row[people];
    EXPECT_EQ(row[objects], "20") << "every object in every subset";
  }
  EXPECT_EQ(people_of, (std::map<std::string, std::string>{{"pose=sitting", "10"}, {"pose=walking", "10"},
                                                           {"visibility=0.4-0.6", "10"}, {"visibility=>=0.9", "10"}}));
  // Verdicts: the paper's R = 0.5 against 0.4, AUC and F, on the same 40 candidates.
  const auto verdicts = CsvRows(dir.File("results/fig9/verdicts.csv"));
  ASSERT_EQ(verdicts.size(), 3u);
  EXPECT_EQ(verdicts[1][0], "R = 0.5 > 0.4");
  EXPECT_EQ(verdicts[1][4], "auc");
  EXPECT_EQ(verdicts[2][4], "f1");
  EXPECT_EQ(verdicts[1][10], "40");
  std::stringstream fig9_table;
  fig9_table << std::ifstream(dir.File("results/fig9/table.md")).rdbuf();
  EXPECT_NE(fig9_table.str().find("| pose | walking | 10 |"), std::string::npos) << fig9_table.str();
  EXPECT_NE(fig9_table.str().find("| R = 0.5 > 0.4 | test_hard |"), std::string::npos) << fig9_table.str();
  // A rerun recomputes nothing: the descriptor and model caches are reused, results are identical.
  std::stringstream first, first_verdicts;
  first_verdicts << std::ifstream(dir.File("results/fig9/verdicts.csv")).rdbuf();
  first << std::ifstream(dir.File("results/fig9/metrics.csv")).rdbuf();
  ASSERT_EQ(testing::RunCommand(Cylhon("fig9") + common + " --out " + dir.File("results/fig9"), &output), 0) << output;
  std::stringstream second;
  second << std::ifstream(dir.File("results/fig9/metrics.csv")).rdbuf();
  EXPECT_EQ(first.str(), second.str());
  std::stringstream second_verdicts;
  second_verdicts << std::ifstream(dir.File("results/fig9/verdicts.csv")).rdbuf();
  EXPECT_EQ(first_verdicts.str(), second_verdicts.str());
}

// --shard K/N splits the sweep points; the shards write no results, and the final run finds every
// point's model in the engine's nodes (it trains nothing new) and writes the results.
TEST(Experiments, ShardedSweepFillsTheCachesForTheFinalRun) {
  testing::TempDir dir("experiments_shards");
  const std::string work = dir.File("work");
  WriteCandidates(work + "/candidates/train.h5", MakeSet(21, 6, 4, "train_"));
  WriteCandidates(work + "/candidates/test_hard.h5", MakeSet(22, 3, 4, "test_"));
  const std::string options = " --quiet --set experiment.work_dir=" + work +
                              " --set experiment.test_datasets=test_hard --set eval.bootstrap_replicates=20"
                              " --set svm.c_grid=4 --set svm.gamma_grid=log2:-7:-7:1 --set svm.folds=2"
                              " --set experiment.radius_values=0.4,0.5,0.6 --set experiment.plot=false";
  std::string output;
  for (const char* shard : {"1/2", "2/2"}) {
    ASSERT_EQ(testing::RunCommand(Cylhon("fig9") + options + " --shard " + shard + " --out " + dir.File("sharded"), &output), 0) << output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.File("sharded/metrics.csv")));
  const auto models = [&] {  // the engine's train nodes (Fig. 9 is a sweep of descriptor.radius_m)
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(work + "/nodes/train"))
      count += std::filesystem::exists(entry.path() / "model.svm") ? 1 : 0;
    return count;
  };
  EXPECT_EQ(models(), 3);  // one model per radius, computed by the two shards
  ASSERT_EQ(testing::RunCommand(Cylhon("fig9") + options + " --out " + dir.File("final"), &output), 0) << output;
  EXPECT_EQ(models(), 3);  // the final run trained nothing new
  EXPECT_TRUE(std::filesystem::exists(dir.File("final/metrics.csv")));
}

// Fig. 9 and Fig. 11 run on the sweep engine (its describe, train and evaluate nodes as `cylhon`
// stages); their scores (roc.csv's thresholds, each score to the last bit) and metrics equal those
// of the experiments' in-process pipeline (cached descriptors, the model trained and scored in
// memory) that computed them before.
TEST(Experiments, Fig9AndFig11OnTheSweepEngineEqualTheInProcessPipeline) {
  testing::TempDir dir("experiments_engine");
  const std::string work = dir.File("work");
  WriteCandidates(work + "/candidates/train.h5", MakeSet(31, 6, 4, "train_", true));
  WriteCandidates(work + "/candidates/test_hard.h5", MakeSet(32, 3, 4, "test_", true));
  const std::vector<std::string> settings = {
      "experiment.work_dir=" + work, "experiment.test_datasets=test_hard", "eval.bootstrap_replicates=20",
      "svm.c_grid=1,16", "svm.gamma_grid=log2:-9:-5:2", "svm.folds=2",
      "experiment.radius_values=0.4,0.5", "experiment.plot=false"};
  std::string options = " --quiet";
  for (const std::string& setting : settings) options += " --set " + setting;
  std::string output;
  ASSERT_EQ(testing::RunCommand(Cylhon("fig9") + options + " --out " + dir.File("engine"), &output), 0) << output;

  ExperimentContext context;
  for (const std::string& setting : settings) context.config.Set(setting);
  context.run = RunOptionsBinding().Parse(context.config);
  const ExperimentSetup setup = ExperimentSetup::From(context);
  const SvmOptions svm = DefaultHyperParameters(setup);
  std::vector<MetricsRow> rows;
  std::vector<LabelledRoc> curves;
  for (const char* radius : {"0.4", "0.5"}) {
    Config one = context.config;
    one.Set(std::string("descriptor.radius_m=") + radius);
    const DescriptorOptions descriptor = DescriptorOptionsBinding().Parse(one);
    const DescriptorSet train = SelectViews(CachedDescriptors(setup, "train", descriptor), false);
    const DescriptorSet test = SelectViews(CachedDescriptors(setup, "test_hard", descriptor), false);
    const auto scores = TrainAndScore(setup, train, test, svm, std::string("r") + radius);
    rows.push_back(Summarise(setup, scores, "cylhon", "test_hard", std::string("radius_m=") + radius));
    curves.push_back(Roc(scores, "cylhon", "test_hard", std::string("radius_m=") + radius));
  }
  WriteMetricsCsv(dir.File("in_process.csv"), rows);
  std::stringstream roc;
  roc << std::ifstream(dir.File("engine/roc.csv")).rdbuf();
  EXPECT_EQ(roc.str(), RocCsv(curves));

  const auto engine = CsvRows(dir.File("engine/metrics.csv"));
  const auto expected = CsvRows(dir.File("in_process.csv"));
  ASSERT_EQ(expected.size(), 3u);
  const auto column = [](const std::vector<std::string>& header, const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  size_t compared = 0;
  for (size_t r = 1; r < expected.size(); ++r) {
    for (size_t e = 1; e < engine.size(); ++e) {
      const size_t breakdown = column(engine[0], "breakdown");
      if (engine[e][2] != expected[r][2] || (breakdown < engine[e].size() && !engine[e][breakdown].empty()))
        continue;
      for (size_t c = 0; c < expected[0].size(); ++c) {
        const size_t at = column(engine[0], expected[0][c]);
        ASSERT_LT(at, engine[e].size()) << expected[0][c];
        EXPECT_EQ(engine[e][at], expected[r][c]) << expected[r][2] << " " << expected[0][c];
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 2u);

  // Fig. 11: CPC, Max-SPC and SPC at the paper's configuration. Its CPC model is Fig. 9's at the
  // configured radius (0.5), the same node: it trains the SPC model only.
  const auto trained = [&] {
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(work + "/nodes/train"))
      count += std::filesystem::exists(entry.path() / "model.svm") ? 1 : 0;
    return count;
  };
  EXPECT_EQ(trained(), 2);
  ASSERT_EQ(testing::RunCommand(Cylhon("fig11") + options + " --out " + dir.File("engine11"), &output), 0) << output;
  EXPECT_EQ(trained(), 3);
  DescriptorOptions all_views = setup.descriptor;
  all_views.views = DescribeViews::kAll;
  const DescriptorSet train_all = CachedDescriptors(setup, "train", all_views);
  const DescriptorSet test_all = CachedDescriptors(setup, "test_hard", all_views);
  const auto cpc = TrainAndScore(setup, SelectViews(train_all, false), SelectViews(test_all, false), svm, "cpc");
  const auto spc = TrainAndScore(setup, SelectViews(train_all, true), SelectViews(test_all, true), svm, "spc");
  ASSERT_FALSE(spc.empty());
  const std::vector<LabelledRoc> curves11 = {Roc(cpc, "CPC", "test_hard", "views"),
                                             Roc(MaxOverViews(spc), "Max-SPC", "test_hard", "views"),
                                             Roc(spc, "SPC", "test_hard", "views")};
  std::stringstream roc11;
  roc11 << std::ifstream(dir.File("engine11/roc.csv")).rdbuf();
  EXPECT_EQ(roc11.str(), RocCsv(curves11));
}

TEST(Experiments, MissingCandidatesNameTheFile) {
  testing::TempDir dir("experiments_missing");
  std::string output;
  EXPECT_EQ(testing::RunCommand(std::string(CYLHON_BINARY) + " experiment table1 --set experiment.work_dir=" +
                                    dir.File("nowhere") + " --out " + dir.File("out"), &output), 1) << output;
  EXPECT_NE(output.find("nowhere/candidates/train.h5"), std::string::npos) << output;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out/metrics.csv")));
}

}  // namespace
}  // namespace cylhon
