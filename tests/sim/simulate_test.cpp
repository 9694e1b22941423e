// Scenes, platform and the recording writer on tiny datasets: generated meshes when the asset cache is
// absent, real assets when present.
#include "sim/simulate.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/atomic_file.h"
#include "core/rng.h"
#include "io/calibration_file.h"
#include "io/oni.h"
#include "io/pcd.h"
#include "sim/platform.h"
#include "sim/scene.h"

namespace cylhon {
namespace {

namespace fs = std::filesystem;

bool HaveAssetCache() { return fs::exists(fs::path(DefaultAssetCache()) / ".fetch_assets.done"); }

std::shared_ptr<AssetSource> Assets() {
  return HaveAssetCache() ? AssetSource::FromCache(DefaultAssetCache()) : AssetSource::Generated();
}

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("cylhon_sim_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

SimulateOptions TinyOptions(bool pcd = false) {
  Config config = Config::Load(std::string(CYLHON_SOURCE_DIR) + "/configs/datasets/tiny.ini");
  if (!HaveAssetCache()) config.Set("dataset.generated_assets=true");
  config.Set(std::string("dataset.write_pcd=") + (pcd ? "true" : "false"));
  // Quarter-size images keep the test in seconds (same field of view).
  config.Set("platform.width=320");
  config.Set("platform.height=240");
  config.Set("platform.focal_px=290");
  return ParseSimulateOptions(config);
}

TEST(Platform, KinectsOnTheRingLookAtTheCentre) {
  const PlatformOptions options;
  const std::vector<KinectPose> kinects = PlatformKinects(options);
  ASSERT_EQ(kinects.size(), 3u);
  for (size_t i = 0; i < kinects.size(); ++i) {
    const Eigen::Vector3d position = kinects[i].world_from_kinect.translation;
    EXPECT_NEAR(position.head<2>().norm(), options.ring_radius_m, 1e-9);
    EXPECT_NEAR(position.z(), options.height_m, 1e-9);
    // Head and feet of a 1.8 m person at the centre are in the image.
    for (const double z : {0.05, 1.0, 1.85}) {
      const Eigen::Vector3d in_kinect = kinects[i].world_from_kinect.Inverse() * Eigen::Vector3d(0, 0, z);
      ASSERT_GT(in_kinect.z(), 0);
      EXPECT_TRUE(kinects[i].intrinsics.Contains(kinects[i].intrinsics.Project(in_kinect))) << z;
    }
    // Camera y (down) points down in the world; x (right) is horizontal.
    const Eigen::Matrix3d R = kinects[i].world_from_kinect.RotationMatrix();
    EXPECT_LT(R.col(1).z(), 0);
    EXPECT_NEAR(R.col(0).z(), 0, 1e-9);
    EXPECT_NEAR(R.determinant(), 1, 1e-9);
  }
  const double azimuth_step = std::atan2(kinects[1].world_from_kinect.translation.y(),
                                         kinects[1].world_from_kinect.translation.x()) * 180 / M_PI;
  EXPECT_NEAR(azimuth_step, 120, 1e-6);
}

TEST(Platform, InitialCalibrationIsTruthPerturbedByTheConfiguredErrors) {
  PlatformOptions options;
  const std::vector<KinectPose> truth = PlatformKinects(options);
  const std::vector<KinectPose> initial = PerturbedKinects(truth, options, 5);
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(RotationDifferenceDeg(truth[i].world_from_kinect, initial[i].world_from_kinect), 3.0, 1e-6);
    EXPECT_NEAR((truth[i].world_from_kinect.translation - initial[i].world_from_kinect.translation).norm(),
                0.05, 1e-9);
  }
  EXPECT_NE(initial[0].world_from_kinect.translation, PerturbedKinects(truth, options, 6)[0].world_from_kinect.translation);
}

TEST(Platform, CalibrationTargetIsSeenWholeByEveryKinect) {
  const std::vector<KinectPose> kinects = PlatformKinects(PlatformOptions());
  const CalibrationTargetOptions target;
  const auto centres = CalibrationTargetCentres(target, kinects, KinectOptions(), 3);
  ASSERT_EQ(static_cast<int>(centres.size()), target.positions);
  for (const Eigen::Vector3d& centre : centres) {
    EXPECT_LE(centre.head<2>().norm(), target.area_radius_m + 1e-9);
  }
  CalibrationTargetOptions impossible = target;
  impossible.min_height_m = impossible.max_height_m = 3.5;
  EXPECT_THROW(CalibrationTargetCentres(impossible, kinects, KinectOptions(), 3), Error);
}

TEST(Dataset, PeopleSplitIsSubjectDisjointDeterministicAndPerPose) {
  const auto assets = Assets();
  DatasetOptions options;
  options.human_poses = "standing, holding";
  options.people = PeoplePool::kTrain;
  const auto train = HumanPool(assets->catalog(), options);
  options.people = PeoplePool::kTest;
  const auto test = HumanPool(assets->catalog(), options);
  std::set<std::string> train_ids, test_ids;
  for (const AssetEntry* e : train) {
    train_ids.insert(e->id);
    EXPECT_FALSE(e->reserved) << e->id;
  }
  for (const AssetEntry* e : test) {
    test_ids.insert(e->id);
    EXPECT_EQ(train_ids.count(e->id), 0u) << e->id;
    EXPECT_FALSE(e->reserved) << e->id;
  }
  std::set<std::string> test_poses;
  for (const AssetEntry* e : test) test_poses.insert(e->pose);
  EXPECT_EQ(test_poses, (std::set<std::string>{"standing", "holding"}));
  EXPECT_FALSE(train.empty());
  options.human_poses = "holding";  // the split does not depend on what else a config selects
  for (const AssetEntry* e : HumanPool(assets->catalog(), options)) EXPECT_EQ(test_ids.count(e->id), 1u);
}

TEST(Dataset, BadPoolsAreNamed) {
  const auto assets = Assets();
  DatasetOptions options;
  options.object_ids = "nolibrary/noasset";
  try {
    ObjectPool(assets->catalog(), options);
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("nolibrary/noasset"), std::string::npos);
  }
  options.human_poses = "dancing";
  EXPECT_THROW(HumanPool(assets->catalog(), options), Error);
  options.human_poses = "standing";
  options.test_people_fraction = 0;
  options.people = PeoplePool::kTest;
  EXPECT_THROW(HumanPool(assets->catalog(), options), Error);
}

TEST(Dataset, MissingAssetCacheTellsToRunFetchAssets) {
  SimulateOptions options = TinyOptions();
  options.dataset.generated_assets = false;
  options.dataset.asset_cache = TempDir("no_cache");
  try {
    Simulate(options, TempDir("never"), 1, Shard(), "test");
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("scripts/fetch_assets.sh"), std::string::npos) << error.what();
  }
}

TEST(Dataset, PlansAreDeterministicAndClutterDoesNotOverlap) {
  const auto assets = Assets();
  SimulateOptions options = TinyOptions();
  options.scene.clutter_min = 3;
  options.scene.clutter_max = 6;
  const auto plans = PlanSessions(options, *assets, 9);
  const auto again = PlanSessions(options, *assets, 9);
  ASSERT_EQ(plans.size(), again.size());
  const auto labels = LabelsOf(plans, "tiny");
  EXPECT_EQ(labels.size(), LabelsOf(again, "tiny").size());
  int human_frames = 0, object_frames = 0;
  for (size_t s = 0; s < plans.size(); ++s) {
    EXPECT_EQ(plans[s].frames.front().asset_id, again[s].frames.front().asset_id);
    EXPECT_DOUBLE_EQ(plans[s].frames.back().yaw_deg, again[s].frames.back().yaw_deg);
    (plans[s].label_class == "human" ? human_frames : object_frames) += plans[s].frames.size();
    for (const Placement& p : plans[s].frames) {
      EXPECT_LE(std::hypot(p.x_m, p.y_m), options.scene.subject_area_radius_m + 1e-9);
      for (const Placement& c : plans[s].clutter) {
        EXPECT_GE(std::hypot(p.x_m - c.x_m, p.y_m - c.y_m), p.radius_m + c.radius_m);
      }
    }
    for (size_t a = 0; a < plans[s].clutter.size(); ++a) {
      for (size_t b = a + 1; b < plans[s].clutter.size(); ++b) {
        const Placement &p = plans[s].clutter[a], &q = plans[s].clutter[b];
        EXPECT_GE(std::hypot(p.x_m - q.x_m, p.y_m - q.y_m), p.radius_m + q.radius_m);
      }
    }
  }
  EXPECT_EQ(human_frames, options.dataset.human_captures);
  EXPECT_EQ(object_frames, options.dataset.object_captures);
}

TEST(Simulate, TinyRecordingRoundTripsAndIsReproducible) {
  const SimulateOptions options = TinyOptions();
  const std::string first = TempDir("first"), second = TempDir("second");
  Simulate(options, first, 4, Shard(), "test");
  Simulate(options, second, 4, Shard(), "test");
  // Same seed: the same bytes in every file.
  size_t files = 0;
  for (const auto& item : fs::recursive_directory_iterator(first)) {
    if (!item.is_regular_file()) continue;
    const fs::path relative = fs::relative(item.path(), first);
    ASSERT_TRUE(fs::exists(fs::path(second) / relative)) << relative;
    EXPECT_EQ(ReadTextFile(item.path().string()), ReadTextFile((fs::path(second) / relative).string()))
        << relative;
    ++files;
  }
  EXPECT_GE(files, 5u);
  // The layout of DESIGN 4.3.
  const RecordingInfo info = ReadRecordingInfo(first);
  EXPECT_EQ(info.kinect_count, 3);
  const auto labels = ReadLabels(first + "/labels.csv");
  EXPECT_EQ(static_cast<int>(labels.size()),
            options.dataset.human_captures + options.dataset.object_captures);
  const Calibration truth = ReadCalibration(first + "/ground_truth.yml");
  const Calibration initial = ReadCalibration(first + "/calibration_initial.yml");
  ASSERT_EQ(truth.kinects.size(), 3u);
  EXPECT_NEAR(RotationDifferenceDeg(truth.kinects[0].world_from_kinect, initial.kinects[0].world_from_kinect),
              3.0, 1e-3);
  for (int k = 1; k <= 3; ++k) {
    EXPECT_TRUE(fs::exists(CalibrationOniPath(first, k)));
    for (const std::string& session : info.sessions) {
      EXPECT_TRUE(fs::exists(SessionOniPath(first, session, k))) << session;
    }
  }
  // Our ONI holds the rendered depth: re-render frame 1 of the first session, Kinect 2.
  const auto assets = options.dataset.generated_assets ? AssetSource::Generated()
                                                       : AssetSource::FromCache(DefaultAssetCache());
  const auto plans = PlanSessions(options, *assets, 4);
  const auto kinects = PlatformKinects(options.platform);
  const Scene scene = ComposeScene(options.scene, *assets, plans[0].frames[1], plans[0].clutter);
  const KinectRenderer renderer(scene);
  const KinectView view = renderer.Render(kinects[1], {kinects[0], kinects[2]}, options.kinect,
                                          SeedFor(4, plans[0].name + "/1/kinect2"));
  const std::vector<OniFrame> frames = ReadOni(SessionOniPath(first, plans[0].name, 2));
  ASSERT_EQ(frames.size(), plans[0].frames.size());
  EXPECT_EQ(frames[1].depth_mm, view.depth_mm);
  EXPECT_GT(view.valid_count(), view.width * view.height / 4);
  int subject_pixels = 0;
  for (int m : view.mesh_index) subject_pixels += m == scene.subject_mesh;
  EXPECT_GT(subject_pixels, 500);
  // Writing over an existing recording is refused.
  EXPECT_THROW(Simulate(options, first, 4, Shard(), "test"), Error);
  fs::remove_all(first);
  fs::remove_all(second);
}

TEST(Simulate, ShardsTogetherWriteTheWholeRecording) {
  SimulateOptions options = TinyOptions();
  options.calibration_target.enabled = false;
  const std::string whole = TempDir("whole"), sharded = TempDir("sharded");
  Simulate(options, whole, 2, Shard(), "test");
  Simulate(options, sharded, 2, Shard{1, 2}, "test");
  Simulate(options, sharded, 2, Shard{2, 2}, "test");
  for (const std::string& session : ReadRecordingInfo(whole).sessions) {
    EXPECT_EQ(ReadTextFile(SessionOniPath(whole, session, 1)), ReadTextFile(SessionOniPath(sharded, session, 1)))
        << session;
  }
  EXPECT_EQ(ReadTextFile(whole + "/labels.csv"), ReadTextFile(sharded + "/labels.csv"));
  fs::remove_all(whole);
  fs::remove_all(sharded);
}

TEST(Simulate, PcdHoldsTheOniDepthInTheCameraFrame) {
  SimulateOptions options = TinyOptions(true);
  options.dataset.human_captures = 1;
  options.dataset.object_captures = 0;
  options.calibration_target.enabled = false;
  const std::string dir = TempDir("pcd");
  Simulate(options, dir, 8, Shard(), "test");
  const std::vector<OniFrame> frames = ReadOni(SessionOniPath(dir, "s0000", 1));
  ASSERT_EQ(frames.size(), 1u);
  const OrganizedCloud cloud = ReadOrganizedPcd(SessionPcdPath(dir, "s0000", 1, 0));
  ASSERT_EQ(cloud.width, options.platform.width);
  ASSERT_EQ(cloud.points_in_camera.size(), frames[0].depth_mm.size());
  int checked = 0;
  for (size_t i = 0; i < frames[0].depth_mm.size(); i += 13) {
    const Eigen::Vector3f& p = cloud.points_in_camera[i];
    if (frames[0].depth_mm[i] == 0) {
      EXPECT_TRUE(std::isnan(p.z()));
    } else {
      EXPECT_NEAR(p.z(), frames[0].depth_mm[i] / 1000.0, 1e-6);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cylhon
