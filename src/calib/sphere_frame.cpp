#include "calib/sphere_frame.h"

namespace cylhon::sphere {

SampledFrame Sample(const std::vector<uint16_t>& depth_mm, const Intrinsics& intrinsics,
                    const SphereDetectorOptions& options,
                    const std::vector<uint16_t>& background_mm, int stride,
                    const Eigen::Vector3d* centre) {
  SampledFrame frame;
  frame.stride = stride;
  int x_end = (intrinsics.width + stride - 1) / stride;
  int y_end = (intrinsics.height + stride - 1) / stride;
  if (centre != nullptr && centre->z() > options.radius_m) {
    const Eigen::Vector2d pixel = intrinsics.Project(*centre);
    const double half_px =
        2.0 * options.radius_m * std::max(intrinsics.fx, intrinsics.fy) /
        std::sqrt(std::max(centre->squaredNorm() - options.radius_m * options.radius_m, 1e-6));
    frame.x_begin =
        std::clamp(static_cast<int>(std::floor((pixel.x() - half_px) / stride)), 0, x_end);
    frame.y_begin =
        std::clamp(static_cast<int>(std::floor((pixel.y() - half_px) / stride)), 0, y_end);
    x_end = std::clamp(static_cast<int>(std::ceil((pixel.x() + half_px) / stride)) + 1,
                       frame.x_begin, x_end);
    y_end = std::clamp(static_cast<int>(std::ceil((pixel.y() + half_px) / stride)) + 1,
                       frame.y_begin, y_end);
  }
  frame.width = x_end - frame.x_begin;
  frame.height = y_end - frame.y_begin;
  const size_t cells = static_cast<size_t>(frame.width) * frame.height;
  frame.points_in_kinect.resize(cells);
  frame.unit_rays.resize(cells);
  frame.valid.assign(cells, 0);
  frame.foreground.assign(cells, 0);
  for (int y = frame.y_begin; y < y_end; ++y) {
    for (int x = frame.x_begin; x < x_end; ++x) {
      const int u = x * stride, v = y * stride;
      const size_t pixel = static_cast<size_t>(v) * intrinsics.width + u;
      const int cell = frame.Index(x, y);
      frame.unit_rays[cell] = intrinsics.Ray(u, v).normalized();
      const double z_m = depth_mm[pixel] * 1e-3;
      if (depth_mm[pixel] == 0 || z_m < options.min_depth_m || z_m > options.max_depth_m) continue;
      frame.points_in_kinect[cell] = intrinsics.BackProject(u, v, z_m);  // eq. 3
      frame.valid[cell] = 1;
      bool is_foreground = true;
      if (!background_mm.empty() && background_mm[pixel] != 0) {
        const double background_z_m = background_mm[pixel] * 1e-3;
        is_foreground = z_m < background_z_m - options.background_margin_m -
                                  3.0 * NoiseSigma(options, background_z_m);
      }
      frame.foreground[cell] = is_foreground ? 1 : 0;
    }
  }
  return frame;
}

}  // namespace cylhon::sphere
