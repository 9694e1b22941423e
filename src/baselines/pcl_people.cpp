#include "baselines/pcl_people.h"

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/people/ground_based_people_detection_app.h>
#include <pcl/people/hog.h>
#include <pcl/people/person_classifier.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>

#include "core/error.h"

#ifndef CYLHON_DATA_DIR
#define CYLHON_DATA_DIR "data"  // the build defines the absolute path of the source tree's data/
#endif

namespace cylhon {
namespace {

using PointT = pcl::PointXYZRGBA;
using RgbCloud = pcl::PointCloud<pcl::RGB>;

// A 16-byte aligned float buffer with slack after it (the HOG input; see the header's guard note).
struct AlignedFloats {
  explicit AlignedFloats(size_t count) : count_(count) {
    const size_t bytes = ((count + kSlackFloats) * sizeof(float) + 15) / 16 * 16;
    data_ = static_cast<float*>(std::aligned_alloc(16, bytes));
    CYLHON_CHECK(data_ != nullptr);
    std::fill_n(data_, bytes / sizeof(float), 0.0f);
  }
  ~AlignedFloats() { std::free(data_); }
  AlignedFloats(const AlignedFloats&) = delete;
  AlignedFloats& operator=(const AlignedFloats&) = delete;
  float* data() { return data_; }
  static constexpr size_t kSlackFloats = 256;  // > any SSE over-reach (4 floats) of HOG's loops

 private:
  size_t count_;
  float* data_ = nullptr;
};

// pcl::people::HOG::compute(I, descriptor) of PCL 1.13 (HOG() defaults: 128×64, 3 channels, 8-px
// bins, 9 orientations, soft binning, clip 0.2) with every work buffer padded. PCL issue #5658: the
// SSE path of gradHist reads and writes 4 floats at once at the last bins of H, past the end of the
// array compute() allocates (valgrind: "Invalid write of size 8" in gradHist). The lanes past the
// end only ever receive + 0, so padding H (and M, O, G) gives PCL's values without touching memory
// outside our buffers.
void GuardedHogCompute(const pcl::people::HOG& hog, float* image, float* descriptor) {
  constexpr int h = 128, w = 64, channels = 3, bin_size = 8, orients = 9;
  constexpr bool soft_bin = true;
  constexpr float clip = 0.2f;
  constexpr int hb = h / bin_size, wb = w / bin_size;
  (void)channels;
  AlignedFloats magnitude(size_t(h) * w), orientation(size_t(h) * w);
  AlignedFloats histogram(size_t(wb) * hb * orients), normalised(size_t(wb) * hb * orients * 4);
  hog.gradMag(image, h, w, channels, magnitude.data(), orientation.data());
  hog.gradHist(magnitude.data(), orientation.data(), h, w, bin_size, orients, soft_bin,
               histogram.data());
  hog.normalization(histogram.data(), h, w, bin_size, orients, clip, normalised.data());
  int k = 0;  // the inner blocks only, as HOG::compute
  for (int l = 0; l < orients * 4; ++l) {
    for (int j = 1; j < wb - 1; ++j) {
      for (int i = 1; i < hb - 1; ++i)
        descriptor[k++] = normalised.data()[i + j * hb + l * hb * wb];
    }
  }
}

// PersonClassifier<pcl::RGB>::evaluate(height_person, xc, yc, image) of PCL 1.13 with the HOG input
// padded (PCL issue #5658, GuardedHogCompute). Same box, border (black), resize, layout and SVM.
double GuardedConfidence(pcl::people::PersonClassifier<pcl::RGB>& classifier, float height_person,
                         float xc, float yc, RgbCloud::Ptr& image) {
  int window_height = 0, window_width = 0;
  std::vector<float> weights;
  float offset = 0;
  classifier.getSVM(window_height, window_width, weights, offset);
  const int height =
      int(std::floor((height_person * window_height) / (0.75 * window_height) + 0.5));
  const int width = int(std::floor((height_person * window_width) / (0.75 * window_height) + 0.5));
  const int xmin = int(std::floor(xc - width / 2 + 0.5));
  const int ymin = int(std::floor(yc - height / 2 + 0.5));
  if (height <= 0 || width <= 0) return std::numeric_limits<double>::quiet_NaN();

  RgbCloud::Ptr box(new RgbCloud);
  classifier.copyMakeBorder(image, box, xmin, ymin, width, height);
  RgbCloud::Ptr sample(new RgbCloud);
  classifier.resize(box, sample, window_width, window_height);

  const size_t delta = size_t(sample->height) * sample->width;
  AlignedFloats sample_float(delta * 3);
  for (std::uint32_t row = 0; row < sample->height; ++row) {
    for (std::uint32_t col = 0; col < sample->width; ++col) {
      const pcl::RGB& pixel = (*sample)(col, row);
      sample_float.data()[row + sample->height * col] = float(pixel.r) / 255;
      sample_float.data()[row + sample->height * col + delta] = float(pixel.g) / 255;
      sample_float.data()[row + sample->height * col + delta * 2] = float(pixel.b) / 255;
    }
  }
  CYLHON_CHECK(window_height == 128 &&
               window_width == 64);  // the HOG geometry GuardedHogCompute assumes
  const pcl::people::HOG hog;
  std::vector<float> descriptor(weights.size() + AlignedFloats::kSlackFloats, 0.0f);
  GuardedHogCompute(hog, sample_float.data(), descriptor.data());
  double confidence = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) confidence += double(weights[i]) * descriptor[i];
  return confidence - offset;
}

}  // namespace

struct PclPeopleDetector::Impl {
  PclPeopleOptions options;
  mutable pcl::people::PersonClassifier<pcl::RGB> classifier;  // the loaded SVM
};

std::string DefaultPclSvmPath() {
  return std::string(CYLHON_DATA_DIR) + "/pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
}

Eigen::Vector4d GroundPlaneInKinect(const Rigid3& world_from_kinect) {
  // world z = e_z · (R x + t) = (Rᵀ e_z) · x + t_z; PCL's sign: normal towards the floor.
  const Eigen::Vector3d up_in_kinect =
      world_from_kinect.RotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  return Eigen::Vector4d(-up_in_kinect.x(), -up_in_kinect.y(), -up_in_kinect.z(),
                         -world_from_kinect.translation.z());
}

OrganizedCloud CloudFromDepth(const std::vector<uint16_t>& depth_mm,
                              const std::vector<uint8_t>& rgb, const Intrinsics& intrinsics) {
  const size_t pixels = size_t(intrinsics.width) * size_t(intrinsics.height);
  if (depth_mm.size() != pixels) {
    throw Error("depth image: " + std::to_string(depth_mm.size()) + " pixels (expected " +
                std::to_string(pixels) + ")");
  }
  if (!rgb.empty() && rgb.size() != pixels * 3) {
    throw Error("RGB image: " + std::to_string(rgb.size()) + " bytes (expected " +
                std::to_string(pixels * 3) + ")");
  }
  OrganizedCloud cloud;
  cloud.width = intrinsics.width;
  cloud.height = intrinsics.height;
  cloud.rgb = rgb.empty() ? std::vector<uint8_t>(pixels * 3, 0) : rgb;
  cloud.points_in_camera.resize(pixels);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const size_t i = size_t(v) * intrinsics.width + u;
      if (depth_mm[i] == 0) {
        cloud.points_in_camera[i] = Eigen::Vector3f(nan, nan, nan);
      } else {
        cloud.points_in_camera[i] =
            intrinsics.BackProject(u, v, depth_mm[i] * 1e-3).cast<float>();  // eq. 3
      }
    }
  }
  return cloud;
}

PclPeopleDetector::PclPeopleDetector(const PclPeopleOptions& options) : impl_(new Impl) {
  impl_->options = options;
  if (!std::filesystem::is_regular_file(options.svm_path)) {
    throw Error(options.svm_path +
                ": PCL's people SVM (trainedLinearSVMForPeopleDetectionWithHOG.yaml) is "
                "missing (set [baselines] pcl_svm_path)");
  }
  if (!impl_->classifier.loadSVMFromFile(options.svm_path)) {
    throw Error(options.svm_path + ": PCL PersonClassifier could not load the SVM");
  }
}

PclPeopleDetector::~PclPeopleDetector() = default;

std::vector<PersonDetection> PclPeopleDetector::Detect(
    const OrganizedCloud& cloud, const Intrinsics& intrinsics,
    const Eigen::Vector4d& ground_in_camera) const {
  CYLHON_CHECK(cloud.points_in_camera.size() == cloud.size());
  CYLHON_CHECK(cloud.rgb.empty() || cloud.rgb.size() == cloud.size() * 3);
  pcl::PointCloud<PointT>::Ptr input(new pcl::PointCloud<PointT>);
  input->width = cloud.width;
  input->height = cloud.height;
  input->is_dense = false;
  input->resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    PointT& point = (*input)[i];
    point.x = cloud.points_in_camera[i].x();
    point.y = cloud.points_in_camera[i].y();
    point.z = cloud.points_in_camera[i].z();
    point.r = cloud.rgb.empty() ? 0 : cloud.rgb[3 * i];
    point.g = cloud.rgb.empty() ? 0 : cloud.rgb[3 * i + 1];
    point.b = cloud.rgb.empty() ? 0 : cloud.rgb[3 * i + 2];
    point.a = 255;
  }
  input->width = cloud.width;
  input->height = cloud.height;

  Eigen::Matrix3f intrinsics_matrix = intrinsics.K().cast<float>();
  const PclPeopleOptions& options = impl_->options;
  pcl::people::GroundBasedPeopleDetectionApp<PointT> app;
  app.setVoxelSize(float(options.voxel_size_m));
  app.setIntrinsics(intrinsics_matrix);
  pcl::people::PersonClassifier<pcl::RGB> no_hog;  // no weights: the app's evaluate() skips HOG
  no_hog.setSVM(128, 64, std::vector<float>(), 0.0f);
  app.setClassifier(no_hog);
  app.setPersonClusterLimits(float(options.min_height_m), float(options.max_height_m),
                             float(options.min_width_m), float(options.max_width_m));
  app.setMinimumDistanceBetweenHeads(float(options.heads_minimum_distance_m));
  app.setSamplingFactor(options.sampling_factor);
  app.setInputCloud(input);
  Eigen::VectorXf ground = ground_in_camera.cast<float>();
  app.setGround(ground);
  std::vector<pcl::people::PersonCluster<PointT>> clusters;
  {
    const auto level = pcl::console::getVerbosityLevel();
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // silence "SVM has not been set!"
    const bool ok = app.compute(clusters);
    pcl::console::setVerbosityLevel(level);
    if (!ok)
      throw Error("PCL people detector: compute() failed (ground, cloud or intrinsics not valid)");
  }

  // The confidence step of GroundBasedPeopleDetectionApp::compute, guarded (header note).
  RgbCloud::Ptr rgb_image(new RgbCloud);
  rgb_image->width = cloud.width;
  rgb_image->height = cloud.height;
  rgb_image->resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    (*rgb_image)[i].r = (*input)[i].r;
    (*rgb_image)[i].g = (*input)[i].g;
    (*rgb_image)[i].b = (*input)[i].b;
  }
  rgb_image->width = cloud.width;
  rgb_image->height = cloud.height;
  std::vector<PersonDetection> detections;
  for (auto& cluster : clusters) {
    Eigen::Vector3f centroid = intrinsics_matrix * cluster.getTCenter();
    centroid /= centroid(2);
    Eigen::Vector3f top = intrinsics_matrix * cluster.getTTop();
    top /= top(2);
    Eigen::Vector3f bottom = intrinsics_matrix * cluster.getTBottom();
    bottom /= bottom(2);
    PersonDetection detection;
    detection.centroid_in_camera = cluster.getTCenter();
    detection.top_in_camera = cluster.getTTop();
    detection.bottom_in_camera = cluster.getTBottom();
    detection.height_m = cluster.getHeight();
    detection.points = cluster.getNumberPoints();
    detection.confidence = GuardedConfidence(impl_->classifier, bottom(1) - top(1), centroid(0),
                                             centroid(1), rgb_image);
    detections.push_back(detection);
  }
  return detections;
}

}  // namespace cylhon
