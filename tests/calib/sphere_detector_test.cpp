#include "calib/sphere_detector.h"

#include <gtest/gtest.h>

#include "calib/synthetic_target.h"

namespace cylhon {
namespace {

struct Frame {
  std::vector<uint16_t> depth_mm;
  Eigen::Vector3d true_centre_in_kinect;
  Intrinsics intrinsics;
};

std::vector<Frame> RenderFrames(int kinect, int positions, bool noise, uint64_t seed,
                                double lateral_sigma_px = 0) {
  const SyntheticRig rig = MakeRingRig(3, positions, 2.5, 0.15, seed);
  SyntheticSceneOptions scene;
  scene.noise = noise;
  scene.lateral_sigma_px = lateral_sigma_px;
  Rng rng(seed + 7);
  std::vector<Frame> frames;
  const KinectCalibration& camera = rig.truth.kinects[kinect];
  for (const Eigen::Vector3d& centre : rig.sphere_centres_in_world) {
    frames.push_back(
        {RenderTargetDepth(camera.intrinsics, camera.world_from_kinect, &centre, scene, &rng),
         camera.world_from_kinect.Inverse() * centre, camera.intrinsics});
  }
  return frames;
}

TEST(SphereDetector, FindsTheSphereNoiseFreeOverRandomPositions) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    for (int kinect = 0; kinect < 3; ++kinect) {
      for (const Frame& frame : RenderFrames(kinect, 2, false, seed)) {
        const SphereDetection detection =
            DetectSphere(frame.depth_mm, frame.intrinsics, SphereDetectorOptions(), seed);
        ASSERT_TRUE(detection.found)
            << detection.reason << " true " << frame.true_centre_in_kinect.transpose() << " found "
            << detection.centre_in_kinect.transpose() << " r " << detection.radius_m;
        // Only the 1 mm depth rounding remains.
        EXPECT_LT((detection.centre_in_kinect - frame.true_centre_in_kinect).norm(), 2e-4)
            << detection.centre_in_kinect.transpose() << " true "
            << frame.true_centre_in_kinect.transpose() << " in " << detection.inlier_count
            << " cov " << detection.coverage;
        EXPECT_LT(detection.rms_m, 1e-3);
        EXPECT_GT(detection.coverage, 0.8);
      }
    }
  }
}

TEST(SphereDetector, FindsTheSphereInKinectNoiseWithAndWithoutBackground) {
  const std::vector<Frame> frames = RenderFrames(1, 5, true, 11);
  std::vector<std::vector<uint16_t>> depth;
  for (const Frame& frame : frames) depth.push_back(frame.depth_mm);
  const std::vector<uint16_t> background = BackgroundDepth(depth);
  ASSERT_EQ(background.size(), depth.front().size());
  for (size_t m = 0; m < frames.size(); ++m) {
    for (bool use_background : {false, true}) {
      const SphereDetection detection =
          DetectSphere(frames[m].depth_mm, frames[m].intrinsics, SphereDetectorOptions(), 100 + m,
                       use_background ? background : std::vector<uint16_t>());
      ASSERT_TRUE(detection.found) << detection.reason;
      EXPECT_LT((detection.centre_in_kinect - frames[m].true_centre_in_kinect).norm(), 0.01)
          << "frame " << m << " background " << use_background;
    }
  }
}

TEST(SphereDetector, WeightedFitIsUnbiasedAndItsCovarianceHonestUnderKinectNoise) {
  // Over random positions and Kinects: the centre errors scaled by the fit's covariance have a mean
  // squared norm (NEES) of about 3, and no mean offset along the line of sight.
  double nees_sum = 0, along_sum = 0, along_sq_sum = 0;
  int count = 0;
  for (uint64_t seed = 1; seed <= 2; ++seed) {
    for (int kinect = 0; kinect < 3; ++kinect) {
      for (const Frame& frame : RenderFrames(kinect, 4, true, seed, 0.4)) {
        const SphereDetection detection =
            DetectSphere(frame.depth_mm, frame.intrinsics, SphereDetectorOptions(), seed);
        ASSERT_TRUE(detection.found) << detection.reason;
        const Eigen::Vector3d error = detection.centre_in_kinect - frame.true_centre_in_kinect;
        nees_sum += error.dot(detection.centre_covariance_in_kinect.inverse() * error);
        const double along = error.dot(frame.true_centre_in_kinect.normalized());
        along_sum += along;
        along_sq_sum += along * along;
        EXPECT_GT(detection.free_radius_sigma_m, 0);
        ++count;
      }
    }
  }
  const double along_mean = along_sum / count;
  const double along_standard_error =
      std::sqrt((along_sq_sum / count - along_mean * along_mean) / count);
  std::printf("%d detections: NEES %.2f (3 expected), line-of-sight offset %.3f ± %.3f mm\n", count,
              nees_sum / count, along_mean * 1e3, along_standard_error * 1e3);
  EXPECT_GT(nees_sum / count, 1.0);
  EXPECT_LT(nees_sum / count, 6.0);
  EXPECT_LT(std::abs(along_mean), 3.0 * along_standard_error + 1e-4);
}

TEST(SphereDetector, SessionRadiusRecoversTheBallFromAWrongNominalRadius) {
  SphereDetectorOptions options;
  options.radius_m = 0.14;  // the ball is 0.15
  std::vector<SphereDetection> detections;
  std::vector<Frame> frames;
  for (int kinect = 0; kinect < 3; ++kinect) {
    for (const Frame& frame : RenderFrames(kinect, 3, true, 4, 0.4)) {
      detections.push_back(DetectSphere(frame.depth_mm, frame.intrinsics, options, 9));
      frames.push_back(frame);
    }
  }
  int used = 0;
  const double radius_m = SessionRadius(detections, options.radius_m, &used);
  EXPECT_EQ(used, 9);
  EXPECT_NEAR(radius_m, 0.15, 5e-4);
  // Fitted again with it, the centres move towards the truth.
  SphereDetectorOptions session = options;
  session.radius_m = radius_m;
  double error_nominal = 0, error_session = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const SphereDetection refit =
        RefitSphere(frames[i].depth_mm, frames[i].intrinsics, session, detections[i]);
    ASSERT_TRUE(refit.found) << refit.reason;
    EXPECT_DOUBLE_EQ(refit.radius_m, radius_m);
    error_nominal += (detections[i].centre_in_kinect - frames[i].true_centre_in_kinect).norm();
    error_session += (refit.centre_in_kinect - frames[i].true_centre_in_kinect).norm();
  }
  EXPECT_LT(error_session, 0.3 * error_nominal);
  // Nothing to pool: the nominal radius.
  EXPECT_DOUBLE_EQ(SessionRadius({}, 0.14, nullptr), 0.14);
}

TEST(SphereDetector, RefinesTheRadiusWhenAsked) {
  const Frame frame = RenderFrames(0, 1, false, 5).front();
  SphereDetectorOptions options;
  options.radius_m = 0.14;  // a slightly wrong prior
  options.refine_radius = true;
  const SphereDetection detection = DetectSphere(frame.depth_mm, frame.intrinsics, options, 3);
  ASSERT_TRUE(detection.found) << detection.reason << " true "
                               << frame.true_centre_in_kinect.transpose();
  EXPECT_NEAR(detection.radius_m, 0.15, 1e-3);
}

TEST(SphereDetector, RejectsFramesWithoutASphere) {
  const SyntheticRig rig = MakeRingRig(3, 0, 2.5, 0.15, 1);
  for (bool noise : {false, true}) {
    SyntheticSceneOptions scene;
    scene.noise = noise;
    Rng rng(3);
    for (const auto& kinect : rig.truth.kinects) {
      const std::vector<uint16_t> room =
          RenderTargetDepth(kinect.intrinsics, kinect.world_from_kinect, nullptr, scene, &rng);
      const SphereDetection detection =
          DetectSphere(room, kinect.intrinsics, SphereDetectorOptions(), 9);
      EXPECT_FALSE(detection.found)
          << "noise " << noise << " c " << detection.centre_in_kinect.transpose() << " in "
          << detection.inlier_count << " cov " << detection.coverage << " rms " << detection.rms_m;
      EXPECT_FALSE(detection.reason.empty());
    }
  }
  const Intrinsics intrinsics;
  const std::vector<uint16_t> empty(static_cast<size_t>(intrinsics.width) * intrinsics.height, 0);
  EXPECT_FALSE(DetectSphere(empty, intrinsics, SphereDetectorOptions(), 1).found);
}

TEST(SphereDetector, RejectsASphereOfTheWrongSize) {
  const Frame frame = RenderFrames(2, 1, false, 8).front();
  SphereDetectorOptions options;
  options.radius_m = 0.4;
  EXPECT_FALSE(DetectSphere(frame.depth_mm, frame.intrinsics, options, 1).found);
}

TEST(SphereDetector, OptionsCheckNamesTheField) {
  SphereDetectorOptions options;
  EXPECT_EQ(options.Check(), "");
  options.radius_m = -1;
  EXPECT_NE(options.Check().find("radius_m"), std::string::npos);
  options = SphereDetectorOptions();
  options.min_depth_m = 7;
  EXPECT_NE(options.Check().find("min_depth_m"), std::string::npos);
}

}  // namespace
}  // namespace cylhon
