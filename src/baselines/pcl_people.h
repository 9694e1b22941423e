// The PCL people detector (Munaro et al. 2012, as shipped in PCL 1.13): ground-plane removal,
// Euclidean clusters, head-based sub-clustering, then PCL's HOG + linear SVM (PersonClassifier,
// trainedLinearSVMForPeopleDetectionWithHOG.yaml) on the RGB crop of each cluster. Paper §3.3,
// Table 2 (PCL-people-SC / -CC). PCL stays in pcl_people.cpp.
//
// Guard for PCL issue #5658 (out-of-bounds SSE reads/writes in pcl::people::HOG::gradHist, fixed
// after Debian's 1.13.0; valgrind shows them on five_people.pcd): the app's own confidence step is
// disabled (it is given a classifier with no weights, so PersonClassifier::evaluate returns before
// calling HOG), and each cluster's confidence is computed here as PersonClassifier::evaluate does
// (same box, PCL's copyMakeBorder and resize, same column-major float layout, w·x − offset), with
// HOG::compute replaced by the same calls (gradMag, gradHist, normalization) on 16-byte aligned
// buffers with slack after them, so the over-reaching lanes (which only add 0) stay in our memory.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/rigid3.h"
#include "io/pcd.h"

namespace cylhon {

/// \brief PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml as vendored in the source tree
/// (data/pcl/, see its PROVENANCE.md): an absolute path fixed at build time.
std::string DefaultPclSvmPath();

/// \brief PCL GroundBasedPeopleDetectionApp's settings (defaults: PCL's and its unit test's).
struct PclPeopleOptions {
  std::string svm_path = DefaultPclSvmPath();  // PCL's SVM
  double voxel_size_m = 0.06;  // voxel grid before clustering (PCL default)
  double min_height_m = 1.3;   // person height limits (PCL test: 1.3 .. 2.3)
  double max_height_m = 2.3;
  double min_width_m = 0.1;  // person width limits (PCL default: 0.1 .. 8)
  double max_width_m = 8.0;
  double heads_minimum_distance_m = 0.3;  // minimum distance between two heads
  int sampling_factor = 1;                // image downsampling before detection
};

/// \brief One PCL person cluster, in the camera frame of the cloud it was found in.
struct PersonDetection {
  Eigen::Vector3f centroid_in_camera = Eigen::Vector3f::Zero();  // PersonCluster::getTCenter
  Eigen::Vector3f bottom_in_camera = Eigen::Vector3f::Zero();    // getTBottom (on the ground plane)
  Eigen::Vector3f top_in_camera = Eigen::Vector3f::Zero();       // getTTop
  double height_m = 0;                                           // getHeight
  int points = 0;                                                // getNumberPoints
  double confidence = 0;  // HOG + SVM (PCL's scale: its unit test accepts people above −1.5)
};

/// \brief The floor z = 0 of the world as plane coefficients (a, b, c, d) in the Kinect's frame,
/// with PCL's sign (normal pointing down, towards the floor, for a camera above it: as
/// five_people's (−0.01, 0.997, 0.077, −1.27)).
Eigen::Vector4d GroundPlaneInKinect(const Rigid3& world_from_kinect);

/// \brief The organized XYZRGB cloud of a depth image (mm, 0 = none) + registered RGB (eq. 3).
OrganizedCloud CloudFromDepth(const std::vector<uint16_t>& depth_mm,
                              const std::vector<uint8_t>& rgb, const Intrinsics& intrinsics);

/// \brief The detector, with PCL's SVM loaded once. Detect is const and thread-safe.
class PclPeopleDetector {
 public:
  /// \brief Loads options.svm_path; throws cylhon::Error naming it when missing or unreadable.
  explicit PclPeopleDetector(const PclPeopleOptions& options = PclPeopleOptions());
  ~PclPeopleDetector();
  PclPeopleDetector(const PclPeopleDetector&) = delete;
  PclPeopleDetector& operator=(const PclPeopleDetector&) = delete;

  /// \brief Every person cluster of one organized cloud (camera frame, with RGB) with its
  /// confidence. \param[in] ground_in_camera  the floor (a, b, c, d) in PCL's sign convention.
  std::vector<PersonDetection> Detect(const OrganizedCloud& cloud, const Intrinsics& intrinsics,
                                      const Eigen::Vector4d& ground_in_camera) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cylhon
