// --method pcl-people's parts that need no PCL run (detect/detect.h): the method's name, that it
// reads no model, and CC's merge of the Kinects' detections by floor NMS.
#include <gtest/gtest.h>

#include <cmath>

#include "detect/detect.h"

namespace cylhon {
namespace {

DetectionRow Row(const std::string& session, int frame, int kinect, double x, double y,
                 double score) {
  DetectionRow row;
  row.session = session;
  row.frame = frame;
  row.kinect = kinect;
  row.method = DetectMethod::kPclPeople;
  row.detection.x_m = x;
  row.detection.y_m = y;
  row.detection.score = score;
  row.detection.facing_deg = NAN;
  return row;
}

TEST(PclPeopleMethod, IsNamedAndNeedsNoModel) {
  EXPECT_EQ(ParseDetectMethod("pcl-people"), DetectMethod::kPclPeople);
  EXPECT_EQ(DetectMethodName(DetectMethod::kPclPeople), "pcl-people");
  EXPECT_FALSE(DetectMethodNeedsModel(DetectMethod::kPclPeople));
  EXPECT_TRUE(DetectMethodNeedsModel(DetectMethod::kScan));
  EXPECT_TRUE(DetectMethodNeedsModel(DetectMethod::kClusters));
  EXPECT_THROW(ParseDetectMethod("pcl"), UsageError);
}

TEST(MergeKinects, OnePersonSeenByTwoKinectsIsOneDetectionWithTheBestConfidence) {
  // Frame s/0: kinect 0 and 1 see the same person 0.1 m apart, kinect 1 someone else 2 m away.
  // Frame s/1: one detection of kinect 2 (a frame of its own, never merged with s/0's).
  const std::vector<DetectionRow> rows = {
      Row("s", 0, 0, 0.0, 0.0, -0.5), Row("s", 0, 1, 0.1, 0.0, 0.7), Row("s", 0, 1, 2.0, 0.0, -1.2),
      Row("s", 1, 2, 0.05, 0.0, -0.1)};
  const std::vector<DetectionRow> merged = MergeKinects(rows, 0.4);
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0].frame, 0);
  EXPECT_DOUBLE_EQ(merged[0].detection.score, 0.7);
  EXPECT_DOUBLE_EQ(merged[0].detection.x_m, 0.1);
  EXPECT_EQ(merged[0].kinect, -1);
  EXPECT_DOUBLE_EQ(merged[1].detection.x_m, 2.0);
  EXPECT_EQ(merged[2].frame, 1);
  EXPECT_TRUE(std::isnan(merged[2].detection.facing_deg));
  // Beyond the radius both stay.
  EXPECT_EQ(MergeKinects(rows, 0.05).size(), 4u);
  EXPECT_TRUE(MergeKinects({}, 0.4).empty());
}

TEST(MergeKinects, TheCsvSaysNanForTheFacingPclDoesNotEstimate) {
  const std::string csv = FormatDetectionsCsv({Row("s", 0, -1, 1.0, 2.0, -0.25)});
  EXPECT_EQ(csv,
            "session,frame,x_m,y_m,score,facing_deg,method\n"
            "s,0,1.000,2.000,-0.2500,nan,pcl-people\n");
}

}  // namespace
}  // namespace cylhon
