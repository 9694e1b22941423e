#include "baselines/hog_crop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "core/error.h"

namespace cylhon {

CropBox PersonCropBox(const std::vector<Eigen::Vector3f>& points_in_world,
                      const KinectCalibration& kinect, const HogCropOptions& options,
                      const std::vector<Eigen::Vector3f>* visibility_in_world) {
  CropBox box;
  if (points_in_world.empty()) return box;
  const Rigid3 kinect_from_world = kinect.world_from_kinect.Inverse();
  const Intrinsics& intrinsics = kinect.intrinsics;

  const auto& visibility = visibility_in_world ? *visibility_in_world : points_in_world;
  for (const Eigen::Vector3f& point_in_world : visibility) {
    const Eigen::Vector3d point_in_kinect = kinect_from_world * point_in_world.cast<double>();
    if (point_in_kinect.z() <= 0) continue;
    if (intrinsics.Contains(intrinsics.Project(point_in_kinect))) ++box.visible_points;
  }

  // PCL PersonCluster: the axis from the floor below the centroid up to the cluster's top.
  Eigen::Vector3d centroid_in_world = Eigen::Vector3d::Zero();
  double top_z_m = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3f& point : points_in_world) {
    centroid_in_world += point.cast<double>();
    top_z_m = std::max(top_z_m, double(point.z()));
  }
  centroid_in_world /= double(points_in_world.size());
  const Eigen::Vector3d bottom_in_world(centroid_in_world.x(), centroid_in_world.y(),
                                        options.floor_z_m);
  const Eigen::Vector3d top_in_world(centroid_in_world.x(), centroid_in_world.y(), top_z_m);
  const Eigen::Vector3d bottom_in_kinect = kinect_from_world * bottom_in_world;
  const Eigen::Vector3d top_in_kinect = kinect_from_world * top_in_world;
  const Eigen::Vector3d centre_in_kinect = 0.5 * (bottom_in_kinect + top_in_kinect);
  if (bottom_in_kinect.z() <= 0 || top_in_kinect.z() <= 0) return box;
  const Eigen::Vector2d bottom_px = intrinsics.Project(bottom_in_kinect);
  const Eigen::Vector2d top_px = intrinsics.Project(top_in_kinect);
  box.centre_px = intrinsics.Project(centre_in_kinect);
  box.pixel_height = bottom_px.y() - top_px.y();

  // PersonClassifier::evaluate (PCL 1.13): window 64×128, person = 0.75 of the window height.
  const double window_height = 128, window_width = 64;
  box.height = int(std::floor((box.pixel_height * window_height) / (0.75 * window_height) + 0.5));
  box.width = int(std::floor((box.pixel_height * window_width) / (0.75 * window_height) + 0.5));
  box.x_min = int(std::floor(box.centre_px.x() - box.width / 2 + 0.5));  // integer halves, as PCL
  box.y_min = int(std::floor(box.centre_px.y() - box.height / 2 + 0.5));
  box.visible = box.visible_points >= options.min_visible_points && box.height > 0 && box.width > 0;
  return box;
}

RgbImage CropWithReplication(const RgbImage& image, const CropBox& box, int width, int height) {
  CYLHON_CHECK(image.width > 0 && image.height > 0);
  CYLHON_CHECK(image.rgb.size() == size_t(image.width) * size_t(image.height) * 3);
  CYLHON_CHECK(box.width > 0 && box.height > 0 && width > 0 && height > 0);
  const cv::Mat source(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  // Pad just enough (replicating the border, SH3D-ASSETS.md) that the box lies inside.
  const int left = std::max(0, -box.x_min);
  const int top = std::max(0, -box.y_min);
  const int right = std::max(0, box.x_min + box.width - image.width);
  const int bottom = std::max(0, box.y_min + box.height - image.height);
  // A box far outside the image only repeats the border: cap the padding to keep memory bounded.
  const int cap = 4 * std::max(image.width, image.height);
  if (left > cap || top > cap || right > cap || bottom > cap) {
    throw Error("HOG crop: box " + std::to_string(box.width) + "x" + std::to_string(box.height) +
                " at (" + std::to_string(box.x_min) + ", " + std::to_string(box.y_min) +
                ") is far outside the image");
  }
  cv::Mat padded;
  cv::copyMakeBorder(source, padded, top, bottom, left, right, cv::BORDER_REPLICATE);
  const cv::Mat crop = padded(cv::Rect(box.x_min + left, box.y_min + top, box.width, box.height));
  cv::Mat resized;
  const bool shrinking = box.width > width || box.height > height;
  cv::resize(crop, resized, cv::Size(width, height), 0, 0,
             shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  RgbImage out;
  out.width = width;
  out.height = height;
  out.rgb.assign(resized.data, resized.data + size_t(width) * size_t(height) * 3);
  return out;
}

double HogPeopleScore(const RgbImage& window) {
  CYLHON_CHECK(window.width == 64 && window.height == 128);
  CYLHON_CHECK(window.rgb.size() == size_t(64 * 128 * 3));
  static const std::vector<float> detector = cv::HOGDescriptor::getDefaultPeopleDetector();
  const cv::HOGDescriptor hog;  // 64×128 window, 16×16 blocks, 8×8 cells, 9 bins (Dalal & Triggs)
  const cv::Mat rgb(128, 64, CV_8UC3, const_cast<uint8_t*>(window.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<float> descriptor;
  hog.compute(bgr, descriptor, cv::Size(8, 8), cv::Size(0, 0));
  CYLHON_CHECK(descriptor.size() + 1 == detector.size());
  double score =
      detector.back();  // ρ: the detector's last coefficient (HOGDescriptor::detect adds it)
  for (size_t i = 0; i < descriptor.size(); ++i) score += double(detector[i]) * descriptor[i];
  return score;
}

double HogCandidateScore(const RgbImage& image, const CropBox& box) {
  if (!box.visible || box.width <= 0 || box.height <= 0)
    return std::numeric_limits<double>::quiet_NaN();
  return HogPeopleScore(CropWithReplication(image, box));
}

}  // namespace cylhon
