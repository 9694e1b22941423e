// Scenes like a room: people seated on the scene's furniture, several people in a room.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.h"
#include "sim/people.h"
#include "sim/shapes.h"
#include "sim/simulate.h"

namespace cylhon {
namespace {

const People& ThePeople() {
  static const auto people = People::Load("");
  return *people;
}

// A chair in the asset frame (front +x): a seat whose top is at 0.46 m and a back behind it.
Mesh TestChair() {
  const Eigen::Vector3f colour(0.4f, 0.3f, 0.2f);
  Mesh chair = MakeBox("chair", {-0.22f, -0.22f, 0.42f}, {0.22f, 0.22f, 0.46f}, colour);
  const Mesh back = MakeBox("back", {-0.22f, -0.22f, 0.46f}, {-0.18f, 0.22f, 0.9f}, colour);
  const int offset = static_cast<int>(chair.vertices.size());
  chair.vertices.insert(chair.vertices.end(), back.vertices.begin(), back.vertices.end());
  for (auto triangle : back.triangles) {
    for (auto& index : triangle) index += offset;
    chair.triangles.push_back(triangle);
    chair.triangle_material.push_back(0);
  }
  return chair;
}

SimulateOptions TinyOptions(const std::vector<std::string>& settings) {
  Config config = Config::Load(std::string(CYLHON_SOURCE_DIR) + "/configs/datasets/tiny.ini");
  config.Set("dataset.generated_assets=true");
  config.Set("platform.width=320");
  config.Set("platform.height=240");
  config.Set("platform.focal_px=290");
  for (const std::string& setting : settings) config.Set(setting);
  return ParseSimulateOptions(config);
}

TEST(Seats, TheSeatOfAChairIsItsTopBelowTheBack) {
  Seat seat;
  ASSERT_TRUE(MeasureSeat(TestChair(), &seat));
  EXPECT_NEAR(seat.height_m, 0.46, 1e-4);
  EXPECT_NEAR(seat.centre.x(), 0.0, 0.02);
  EXPECT_NEAR(seat.centre.y(), 0.0, 0.02);
  // A box as tall as a wardrobe has no seat below 0.7 m.
  EXPECT_FALSE(
      MeasureSeat(MakeBox("box", {-0.3f, -0.3f, 0}, {0.3f, 0.3f, 1.8f}, {1, 1, 1}), &seat));
}

TEST(Seats, ASeatedPersonSitsOnTheFurnitureInsteadOfAStool) {
  Seat seat;
  seat.mesh = std::make_shared<const Mesh>(TestChair());
  ASSERT_TRUE(MeasureSeat(*seat.mesh, &seat));
  body::PoseSpec pose = body::PoseSpec::Draw(body::PoseFamily::kSitting, 4);
  pose.seat_height_m = seat.height_m;
  const PersonMeshes person = ThePeople().Build(People::Subject("test", 4), pose, &seat);
  ASSERT_EQ(person.meshes.size(), 2u);
  ASSERT_EQ(person.meshes[1].vertices.size(),
            seat.mesh->vertices.size());  // the chair, not a stool
  // The chair's seat in the person's frame, and the body's lowest point above it: the buttocks.
  Eigen::Vector3f low = person.meshes[1].vertices.front(), high = low;
  for (const auto& v : person.meshes[1].vertices) low = low.cwiseMin(v), high = high.cwiseMax(v);
  float contact = 10;
  for (const auto& v : person.meshes[0].vertices) {
    const bool over_seat = v.x() > low.x() + 0.05f && v.x() < high.x() - 0.05f &&
                           v.y() > low.y() + 0.05f && v.y() < high.y() - 0.05f;
    if (over_seat && v.z() > 0.3f) contact = std::min(contact, v.z());
  }
  EXPECT_NEAR(contact, 0.46, 0.05);
  // The person faces away from the back (+x): the knees are ahead of the seat's middle.
  float front = -10;
  for (const auto& v : person.meshes[0].vertices) front = std::max(front, v.x());
  EXPECT_GT(front, 0.5f * (low.x() + high.x()) + 0.2f);
}

TEST(Seats, FurnitureWithoutASeatIsRefusedNamingTheKey) {
  const SimulateOptions options =
      TinyOptions({"scene.seat_ids=generated/cabinet", "dataset.makehuman_poses=sitting"});
  try {
    PlanSessions(options, *AssetSource::Generated(), 1, &ThePeople());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seat_ids"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("generated/cabinet"), std::string::npos) << e.what();
  }
}

TEST(SeveralPeople, FurtherPeopleAreLabelledApartAndMeasured) {
  const SimulateOptions options = TinyOptions(
      {"dataset.human_captures=3", "dataset.object_captures=0", "dataset.frames_per_session=1",
       "scene.extra_people_min=2", "scene.extra_people_max=2", "scene.clutter_min=2",
       "scene.clutter_max=2", "scene.clutter_area_radius_m=2.2"});
  const auto assets = AssetSource::Generated();
  const auto plans = PlanSessions(options, *assets, 3, &ThePeople(), [&](SessionPlan* plan) {
    MeasureSession(plan, options, *assets, &ThePeople());
    return true;
  });
  ASSERT_EQ(plans.size(), 3u);
  std::set<std::string> people;
  for (const SessionPlan& plan : plans) {
    ASSERT_EQ(plan.extra_people.size(), 2u) << plan.name;
    people.insert(plan.frames[0].asset_id);
    std::vector<const Placement*> all = {&plan.frames[0]};
    for (const ExtraPerson& extra : plan.extra_people) {
      EXPECT_TRUE(people.insert(extra.person.id).second) << "a person twice: " << extra.person.id;
      EXPECT_GE(extra.frames[0].visible_fraction, 0.0);
      EXPECT_LE(extra.frames[0].visible_fraction, 1.0);
      EXPECT_FALSE(extra.frames[0].pose.empty());
      all.push_back(&extra.frames[0]);
    }
    for (const Placement& clutter : plan.clutter) all.push_back(&clutter);
    for (size_t a = 0; a < all.size(); ++a)
      for (size_t b = a + 1; b < all.size(); ++b)
        EXPECT_GE(std::hypot(all[a]->x_m - all[b]->x_m, all[a]->y_m - all[b]->y_m),
                  all[a]->radius_m + all[b]->radius_m)
            << plan.name << ": footprints " << a << " and " << b << " overlap";
  }
  // labels.csv: every person of a frame is a human row, the clutter object rows.
  int humans = 0, objects = 0;
  for (const FrameLabel& label : LabelsOf(plans, "tiny")) {
    (label.label_class == "human" ? humans : objects)++;
    if (label.label_class == "human") EXPECT_FALSE(std::isnan(label.visible_fraction));
  }
  EXPECT_EQ(humans, 9);
  EXPECT_EQ(objects, 6);
}

TEST(SeveralPeople, TheSubjectsDrawsDoNotDependOnTheFurtherPeople) {
  // The further people and the seats draw from their own streams: adding them moves nobody else.
  const auto assets = AssetSource::Generated();
  const auto alone = PlanSessions(TinyOptions({}), *assets, 7, &ThePeople());
  const auto crowded =
      PlanSessions(TinyOptions({"scene.extra_people_max=2"}), *assets, 7, &ThePeople());
  ASSERT_EQ(alone.size(), crowded.size());
  for (size_t i = 0; i < alone.size(); ++i) {
    EXPECT_EQ(alone[i].frames[0].asset_id, crowded[i].frames[0].asset_id);
    EXPECT_EQ(alone[i].frames[0].x_m, crowded[i].frames[0].x_m);
    EXPECT_EQ(alone[i].frames[0].yaw_deg, crowded[i].frames[0].yaw_deg);
  }
}

TEST(SeveralPeople, PeopleBesideSomeoneNearlyTouchAndOverlapNobody) {
  // extra_people_beside_share = 1: every further person stands within the gap of a person placed
  // before (the subject or an earlier further person), overlapping no one (a crowd that touches).
  const double gap_max_m = 0.1;
  const SimulateOptions options = TinyOptions(
      {"dataset.human_captures=4", "dataset.object_captures=0", "dataset.frames_per_session=1",
       "scene.extra_people_min=3", "scene.extra_people_max=3", "scene.clutter_min=0",
       "scene.clutter_max=0", "scene.clutter_area_radius_m=2.2",
       "scene.extra_people_beside_share=1", "scene.extra_people_beside_gap_max_m=0.1"});
  const auto assets = AssetSource::Generated();
  const auto plans = PlanSessions(options, *assets, 5, &ThePeople());
  ASSERT_EQ(plans.size(), 4u);
  int placed = 0;
  for (const SessionPlan& plan : plans) {
    std::vector<const Placement*> before = {&plan.frames[0]};
    for (const ExtraPerson& extra : plan.extra_people) {
      const Placement& self = extra.frames[0];
      double nearest_gap = INFINITY;
      for (const Placement* other : before) {
        const double gap = std::hypot(self.x_m - other->x_m, self.y_m - other->y_m) -
                           self.radius_m - other->radius_m;
        EXPECT_GE(gap, -1e-6) << plan.name << ": " << self.asset_id << " overlaps someone";
        nearest_gap = std::min(nearest_gap, gap);
      }
      EXPECT_LE(nearest_gap, gap_max_m + 1e-6) << plan.name << ": " << self.asset_id;
      EXPECT_LE(std::hypot(self.x_m, self.y_m) + self.radius_m, 2.2 + 1e-6);
      before.push_back(&self);
      ++placed;
    }
  }
  EXPECT_GE(placed, 8);  // a few may not fit, most do
}

}  // namespace
}  // namespace cylhon
