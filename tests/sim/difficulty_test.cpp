// The labels' difficulty measures on hand-made scenes: occlusion and the nearest object.
#include "sim/difficulty.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/platform.h"
#include "sim/shapes.h"

namespace cylhon {
namespace {

Scene RoomAndPillar() {
  Scene scene;
  scene.meshes.push_back(MakeRoom(6.5f, 6.5f, 2.8f));
  scene.meshes.push_back(MakeBox("subject", {-0.2f, -0.2f, 0.0f}, {0.2f, 0.2f, 1.7f}));
  scene.subject_mesh = 1;
  return scene;
}

TEST(Difficulty, AnUnoccludedSubjectIsFullyVisibleAndAlone) {
  const FrameDifficulty d =
      MeasureDifficulty(RoomAndPillar(), {}, PlatformKinects(PlatformOptions()), 8);
  EXPECT_DOUBLE_EQ(d.visible_fraction, 1.0);
  EXPECT_TRUE(std::isinf(d.nearest_object_m));
}

TEST(Difficulty, AScreenBeforeOneKinectHidesAboutAThird) {
  const auto kinects = PlatformKinects(PlatformOptions());
  Scene scene = RoomAndPillar();
  // A tall screen halfway between the subject and Kinect 1, wide enough to hide the pillar from it.
  const Eigen::Vector3d k1 = kinects[0].world_from_kinect.translation;
  const Eigen::Vector2f mid = (0.5 * k1.head<2>()).cast<float>();
  scene.meshes.push_back(MakeBox("screen", {mid.x() - 0.5f, mid.y() - 0.5f, 0.0f},
                                 {mid.x() + 0.5f, mid.y() + 0.5f, 2.5f}));
  const FrameDifficulty d = MeasureDifficulty(scene, {}, kinects, 8);
  EXPECT_GT(d.visible_fraction, 0.5);
  EXPECT_LT(d.visible_fraction, 0.8);
  // The screen's nearest face is ~1.35 m − 0.5 m from the centre; the pillar reaches 0.2–0.28 m.
  EXPECT_GT(d.nearest_object_m, 0.5);
}

TEST(Difficulty, NearestObjectIsTheGapBetweenSurfaces) {
  Scene scene = RoomAndPillar();
  scene.meshes.push_back(MakeBox("table", {0.5f, -0.4f, 0.0f}, {1.3f, 0.4f, 0.75f}));
  const FrameDifficulty d = MeasureDifficulty(scene, {}, PlatformKinects(PlatformOptions()), 8);
  EXPECT_NEAR(d.nearest_object_m, 0.3, 1e-4);  // pillar face x = 0.2, table face x = 0.5
}

TEST(Difficulty, PropsAreNeitherOccludersNorNeighbours) {
  Scene scene = RoomAndPillar();
  scene.meshes.push_back(MakeBox("stool", {0.2f, -0.2f, 0.0f}, {0.6f, 0.2f, 0.45f}));  // touching
  const FrameDifficulty d = MeasureDifficulty(scene, {2}, PlatformKinects(PlatformOptions()), 8);
  EXPECT_DOUBLE_EQ(d.visible_fraction, 1.0);
  EXPECT_TRUE(std::isinf(d.nearest_object_m));
}

}  // namespace
}  // namespace cylhon
