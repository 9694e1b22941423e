// Per-view normals (paper §2.2: least-squares plane fit, Holz et al. 2012) with PCL: integral images on
// the organized view, or a k-nearest-neighbour plane fit; oriented towards the sensor.
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "cpc/stages.h"

namespace cylhon {
namespace {

bool IsFinite(const Eigen::Vector3f& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// Keeps a point with a usable normal, flipped so that n · (sensor − p) > 0 (sensor at the origin).
void Keep(const Eigen::Vector3f& point, Eigen::Vector3f normal, int kinect, OrientedCloud* out,
          size_t* degenerate) {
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

// The fallback for a pixel whose integral-image normal is undefined (its window crosses a depth edge,
// or the part is only a few pixels wide): the least-squares plane of its organized neighbours within
// `radius_px` on the same surface (depth within max_depth_change · z, PCL's edge rule). Neighbours
// on a line (a pole, a leg, a broom stick one pixel wide) fix no plane; there the normal is the
// direction to the sensor made perpendicular to the line — the normal of a thin cylinder's visible
// middle. False (dropped) with fewer than three neighbours or when they coincide.
bool EdgeNormal(const OrganizedView& view, int u, int v, int radius_px, double max_depth_change,
                Eigen::Vector3f* normal) {
  const Eigen::Vector3f& centre = view.points_in_camera[static_cast<size_t>(v) * view.width + u];
  const float tolerance_m = static_cast<float>(max_depth_change) * centre.z();
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  // The outer products' six distinct sums (xx, xy, xz, yy, yz, zz): l_i·l_j and l_j·l_i are the same
  // float, so the symmetric matrix built from them is the one the nine sums would give.
  float xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  int count = 0;
  for (int dv = -radius_px; dv <= radius_px; ++dv) {
    const int row = v + dv;
    if (row < 0 || row >= view.height) continue;
    for (int du = -radius_px; du <= radius_px; ++du) {
      const int column = u + du;
      if (column < 0 || column >= view.width) continue;
      const Eigen::Vector3f& point = view.points_in_camera[static_cast<size_t>(row) * view.width + column];
      if (!IsFinite(point) || std::abs(point.z() - centre.z()) > tolerance_m) continue;
      const Eigen::Vector3f local = point - centre;  // centred on the pixel: no cancellation
      sum += local;
      xx += local.x() * local.x();
      xy += local.x() * local.y();
      xz += local.x() * local.z();
      yy += local.y() * local.y();
      yz += local.y() * local.z();
      zz += local.z() * local.z();
      ++count;
    }
  }
  if (count < 3) return false;
  Eigen::Matrix3f sum_outer;
  sum_outer << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  const Eigen::Vector3f mean = sum / static_cast<float>(count);
  const Eigen::Matrix3f covariance = sum_outer / static_cast<float>(count) - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver;
  solver.computeDirect(covariance);  // closed form for 3x3: a few times faster than the iterative one
  const Eigen::Vector3f eigenvalues = solver.eigenvalues();  // ascending
  if (!(eigenvalues[2] > 1e-12f)) return false;                // the neighbours coincide
  constexpr float kLineRatio = 0.05f;  // a spread below 5 % of the length across it: a line
  if (eigenvalues[1] > kLineRatio * eigenvalues[2]) {
    *normal = solver.eigenvectors().col(0);
  } else {
    const Eigen::Vector3f along = solver.eigenvectors().col(2);
    const Eigen::Vector3f to_sensor = -centre;
    *normal = to_sensor - to_sensor.dot(along) * along;
    if (!(normal->norm() > 1e-6f)) return false;  // the line points at the sensor
  }
  normal->normalize();
  return IsFinite(*normal);
}

}  // namespace

OrganizedView FillDropouts(const OrganizedView& view, double max_depth_change) {
  OrganizedView out = view;
  const auto at = [&view](int u, int v) -> const Eigen::Vector3f& {
    return view.points_in_camera[static_cast<size_t>(v) * view.width + u];
  };
  // Both on one surface: the nearer's depth within max_depth_change of it (PCL's edge rule).
  const auto fill = [max_depth_change](const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                       Eigen::Vector3f* filled) {
    if (!IsFinite(a) || !IsFinite(b)) return false;
    if (std::abs(a.z() - b.z()) > static_cast<float>(max_depth_change) * std::min(a.z(), b.z()))
      return false;
    *filled = 0.5f * (a + b);
    return true;
  };
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      if (IsFinite(at(u, v))) continue;
      Eigen::Vector3f& target = out.points_in_camera[static_cast<size_t>(v) * view.width + u];
      if (u > 0 && u + 1 < view.width && fill(at(u - 1, v), at(u + 1, v), &target)) continue;
      if (v > 0 && v + 1 < view.height) fill(at(u, v - 1), at(u, v + 1), &target);
    }
  }
  return out;
}

std::vector<Eigen::Vector3f> IntegralImageNormals(const OrganizedView& given,
                                                  const ReconstructOptions& options) {
  CYLHON_CHECK(options.normal_method != NormalMethod::kKnnPlaneFit);
  const bool filled = options.normal_method == NormalMethod::kIntegralAverageGradientFilled;
  const OrganizedView filled_view = filled ? FillDropouts(given, options.max_depth_change) : OrganizedView();
  const OrganizedView& view = filled ? filled_view : given;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Eigen::Vector3f> out(view.points_in_camera.size(), Eigen::Vector3f::Constant(nan));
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
  if (valid == 0 || view.width < 3 || view.height < 3) return out;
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
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = Eigen::Vector3f(normals[i].normal_x, normals[i].normal_y, normals[i].normal_z);
  return out;
}

OrientedCloud FinishViewNormals(const OrganizedView& view,
                                const std::vector<Eigen::Vector3f>& integral_normals, int kinect,
                                const ReconstructOptions& options, int first_row, int end_row,
                                size_t* degenerate, size_t* edge_fallbacks) {
  CYLHON_CHECK(integral_normals.size() == view.points_in_camera.size());
  CYLHON_CHECK(0 <= first_row && first_row <= end_row && end_row <= view.height);
  // Counted here and added once: threads finishing bands of one view write neighbouring counters.
  size_t dropped_here = 0, fallbacks_here = 0;
  OrientedCloud out;
  const size_t first = static_cast<size_t>(first_row) * view.width;
  const size_t end = static_cast<size_t>(end_row) * view.width;
  size_t readings = 0;
  for (size_t i = first; i < end; ++i) readings += IsFinite(view.points_in_camera[i]);
  out.points.reserve(readings);
  out.normals.reserve(readings);
  out.kinect.reserve(readings);
  const bool organized = view.width >= 3 && view.height >= 3;
  const int radius_px = std::max(1, static_cast<int>(std::lround(options.normal_smoothing_px / 3)));
  for (size_t i = first; i < end; ++i) {
    const Eigen::Vector3f& point = view.points_in_camera[i];
    if (!IsFinite(point)) continue;
    if (!organized) {  // no integral image was computed: every reading is dropped
      ++dropped_here;
      continue;
    }
    Eigen::Vector3f normal = integral_normals[i];
    Eigen::Vector3f fallback;
    if (options.edge_normals && !normal.allFinite() &&
        EdgeNormal(view, static_cast<int>(i % view.width), static_cast<int>(i / view.width), radius_px,
                   options.max_depth_change, &fallback)) {
      normal = fallback;
      ++fallbacks_here;
    }
    Keep(point, normal, kinect, &out, &dropped_here);
  }
  if (degenerate) *degenerate += dropped_here;
  if (edge_fallbacks) *edge_fallbacks += fallbacks_here;
  return out;
}

OrientedCloud EstimateViewNormals(const OrganizedView& view, int kinect,
                                  const ReconstructOptions& options, size_t* degenerate,
                                  size_t* edge_fallbacks) {
  if (options.normal_method != NormalMethod::kKnnPlaneFit) {
    return FinishViewNormals(view, IntegralImageNormals(view, options), kinect, options, 0,
                             view.height, degenerate, edge_fallbacks);
  }
  size_t local_degenerate = 0;
  size_t* dropped = degenerate ? degenerate : &local_degenerate;
  OrientedCloud out;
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
    const pcl::Normal& normal = normals[i];
    Keep((*cloud)[i].getVector3fMap(), Eigen::Vector3f(normal.normal_x, normal.normal_y, normal.normal_z),
         kinect, &out, dropped);
  }
  return out;
}

}  // namespace cylhon
