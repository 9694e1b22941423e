// Per-view normals (paper §2.2: least-squares plane fit, Holz et al. 2012) with PCL: integral images on
// the organized view, or a k-nearest-neighbour plane fit; oriented towards the sensor.
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>

#include "cpc/stages.h"

namespace cylhon {
namespace {

bool IsFinite(const Eigen::Vector3f& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// Keeps a point with a usable normal, flipped so that n · (sensor − p) > 0 (sensor at the origin).
void Keep(const Eigen::Vector3f& point, const pcl::Normal& pcl_normal, int kinect, OrientedCloud* out,
          size_t* degenerate) {
  Eigen::Vector3f normal(pcl_normal.normal_x, pcl_normal.normal_y, pcl_normal.normal_z);
  const float norm = normal.norm();
  if (!IsFinite(normal) || !(std::abs(norm - 1.0f) < 0.1f)) {
    ++*degenerate;
    return;
  }
  normal /= norm;
  if (normal.dot(-point) < 0) normal = -normal;
  out->points.push_back(point);
  out->normals.push_back(normal);
  out->kinect.push_back(static_cast<int8_t>(kinect));
}

}  // namespace

OrientedCloud EstimateViewNormals(const OrganizedView& view, int kinect,
                                  const ReconstructOptions& options, size_t* degenerate) {
  size_t local_degenerate = 0;
  size_t* dropped = degenerate ? degenerate : &local_degenerate;
  OrientedCloud out;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (options.normal_method == NormalMethod::kKnnPlaneFit) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& point : view.points_in_camera) {
      if (IsFinite(point)) cloud->push_back(pcl::PointXYZ(point.x(), point.y(), point.z()));
    }
    if (cloud->size() < 3) {
      *dropped += cloud->size();
      return out;
    }
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
    estimation.setInputCloud(cloud);
    estimation.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    estimation.setKSearch(options.normal_k);
    estimation.setViewPoint(0, 0, 0);
    pcl::PointCloud<pcl::Normal> normals;
    estimation.compute(normals);
    out.points.reserve(cloud->size());
    for (size_t i = 0; i < cloud->size(); ++i) {
      Keep((*cloud)[i].getVector3fMap(), normals[i], kinect, &out, dropped);
    }
    return out;
  }

  // Integral images need an organized cloud: NaN where there is no reading.
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->width = view.width;
  cloud->height = view.height;
  cloud->is_dense = false;
  cloud->points.resize(view.points_in_camera.size());
  size_t valid = 0;
  for (size_t i = 0; i < view.points_in_camera.size(); ++i) {
    const Eigen::Vector3f& point = view.points_in_camera[i];
    if (IsFinite(point)) {
      (*cloud)[i] = pcl::PointXYZ(point.x(), point.y(), point.z());
      ++valid;
    } else {
      (*cloud)[i] = pcl::PointXYZ(nan, nan, nan);
    }
  }
  if (valid == 0 || view.width < 3 || view.height < 3) {
    *dropped += valid;
    return out;
  }
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setNormalEstimationMethod(
      options.normal_method == NormalMethod::kIntegralCovariance
          ? pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal>::COVARIANCE_MATRIX
          : pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal>::AVERAGE_3D_GRADIENT);
  estimation.setMaxDepthChangeFactor(static_cast<float>(options.max_depth_change));
  estimation.setNormalSmoothingSize(static_cast<float>(options.normal_smoothing_px));
  estimation.setViewPoint(0, 0, 0);
  estimation.setInputCloud(cloud);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  out.points.reserve(valid);
  for (size_t i = 0; i < cloud->size(); ++i) {
    const Eigen::Vector3f& point = view.points_in_camera[i];
    if (IsFinite(point)) Keep(point, normals[i], kinect, &out, dropped);
  }
  return out;
}

}  // namespace cylhon
