#include "detect/preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/oni.h"
#include "io/pcd.h"
#include "io/recording.h"

namespace cylhon {
namespace {

constexpr double kNearM = 0.1;       // cylinder segments nearer the camera than this are cut off
constexpr int kCircleSamples = 48;   // polyline vertices per projected circle
constexpr double kGreyNearM = 0.4;   // grey depth: this near is light ...
constexpr double kGreyFarM = 6.0;    // ... this far is dark
constexpr double kTopMarginM = 0.4;  // the top view's margin around what it shows
constexpr int kTopBandPx = 44;       // the top view's caption band (two lines)

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);

// Red at min_score, yellow half-way, green at 1 (BGR).
cv::Scalar ScoreColour(double score, double min_score) {
  const double t = std::clamp((score - min_score) / std::max(1e-9, 1.0 - min_score), 0.0, 1.0);
  const double red = t < 0.5 ? 255 : 255 * 2 * (1 - t);
  const double green = t < 0.5 ? 255 * 2 * t : 255;
  return cv::Scalar(0, green, red);
}

// Legible on any background: a black outline under the text.
void Text(cv::Mat* image, const std::string& text, cv::Point at, const cv::Scalar& colour,
          double scale = 0.5) {
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, 3, cv::LINE_AA);
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string ScoreText(double score) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f", score);
  return text;
}

cv::Point ToPixel(const Eigen::Vector2d& pixel) {
  const double limit = 1e6;  // cv::line clips to the image; this keeps cvRound in int range
  return cv::Point(cvRound(std::clamp(pixel.x(), -limit, limit)),
                   cvRound(std::clamp(pixel.y(), -limit, limit)));
}

// A world segment drawn into a Kinect's image, cut at the near plane.
void DrawWorldSegment(cv::Mat* image, const KinectCalibration& kinect,
                      const Rigid3& kinect_from_world, const Eigen::Vector3d& a_in_world,
                      const Eigen::Vector3d& b_in_world, const cv::Scalar& colour, int thickness) {
  Eigen::Vector3d a = kinect_from_world * a_in_world;
  Eigen::Vector3d b = kinect_from_world * b_in_world;
  if (a.z() < kNearM && b.z() < kNearM) return;
  if (a.z() < kNearM) a = b + (a - b) * ((b.z() - kNearM) / (b.z() - a.z()));
  if (b.z() < kNearM) b = a + (b - a) * ((a.z() - kNearM) / (a.z() - b.z()));
  cv::line(*image, ToPixel(kinect.intrinsics.Project(a)), ToPixel(kinect.intrinsics.Project(b)),
           colour, thickness, cv::LINE_AA);
}

// The detection's cylinder in one Kinect's image: both circles, the two silhouette lines (the
// verticals through the circle's tangent points seen from the camera) and a facing line on the
// floor.
void DrawCylinder(cv::Mat* image, const KinectCalibration& kinect, const Detection& detection,
                  const PreviewOptions& options) {
  const Rigid3 kinect_from_world = kinect.world_from_kinect.Inverse();
  const cv::Scalar colour = ScoreColour(detection.score, options.min_score);
  const Eigen::Vector2d centre(detection.x_m, detection.y_m);
  const double radius = options.radius_m, height = options.height_m;
  const auto on_circle = [&](double angle_rad, double z) {
    return Eigen::Vector3d(centre.x() + radius * std::cos(angle_rad),
                           centre.y() + radius * std::sin(angle_rad), z);
  };
  for (double z : {0.0, height}) {
    for (int i = 0; i < kCircleSamples; ++i) {
      const double step = 2 * M_PI / kCircleSamples;
      DrawWorldSegment(image, kinect, kinect_from_world, on_circle(i * step, z),
                       on_circle((i + 1) * step, z), colour, 2);
    }
  }
  const Eigen::Vector3d camera_in_world = kinect.world_from_kinect.translation;
  const Eigen::Vector2d to_camera = camera_in_world.head<2>() - centre;
  if (to_camera.norm() > radius) {
    const double toward = std::atan2(to_camera.y(), to_camera.x());
    const double half_angle = std::acos(radius / to_camera.norm());
    for (double angle : {toward - half_angle, toward + half_angle}) {
      DrawWorldSegment(image, kinect, kinect_from_world, on_circle(angle, 0),
                       on_circle(angle, height), colour, 2);
    }
  }
  const double facing_rad = detection.facing_deg * M_PI / 180.0;
  const Eigen::Vector3d foot(centre.x(), centre.y(), 0);
  DrawWorldSegment(image, kinect, kinect_from_world, foot, on_circle(facing_rad, 0), colour, 2);
}

// The detection's score above its cylinder's top (kept inside the image).
void DrawScore(cv::Mat* image, const KinectCalibration& kinect, const Detection& detection,
               const PreviewOptions& options) {
  const Eigen::Vector3d top_in_kinect =
      kinect.world_from_kinect.Inverse() *
      Eigen::Vector3d(detection.x_m, detection.y_m, options.height_m);
  if (top_in_kinect.z() > kNearM) {
    const cv::Point at = ToPixel(kinect.intrinsics.Project(top_in_kinect));
    const cv::Point clamped(std::clamp(at.x - 16, 2, image->cols - 40),
                            std::clamp(at.y - 6, 14, image->rows - 4));
    Text(image, ScoreText(detection.score), clamped,
         ScoreColour(detection.score, options.min_score));
  }
}

// A Kinect's tile: its RGB (BGR for OpenCV), or its depth in grey (light = near, black = none).
cv::Mat KinectTile(const OrganizedView& view, const KinectImage* image) {
  if (image != nullptr && !image->rgb.empty()) {
    const cv::Mat rgb(image->height, image->width, CV_8UC3,
                      const_cast<uint8_t*>(image->rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    return bgr;
  }
  cv::Mat grey(view.height, view.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const float z = view.points_in_camera[size_t(v) * view.width + u].z();
      if (!std::isfinite(z)) continue;
      const double t = std::clamp((z - kGreyNearM) / (kGreyFarM - kGreyNearM), 0.0, 1.0);
      const auto level = static_cast<uchar>(230 - 180 * t);
      grey.at<cv::Vec3b>(v, u) = cv::Vec3b(level, level, level);
    }
  }
  return grey;
}

// The top view: world x to the right, y up, a metre grid, the cloud in grey, the Kinects (white,
// with their viewing direction), each detection's footprint circle and facing arrow.
cv::Mat TopView(const std::vector<Eigen::Vector3f>& points_in_world,
                const std::vector<Detection>& detections, const Calibration& calibration,
                const PreviewOptions& options) {
  const int size = options.top_view_px;
  Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d high = -low;
  const auto include = [&](const Eigen::Vector2d& xy, double margin) {
    low = low.cwiseMin(xy - Eigen::Vector2d::Constant(margin));
    high = high.cwiseMax(xy + Eigen::Vector2d::Constant(margin));
  };
  for (const auto& point : points_in_world) {
    if (point.allFinite()) include(point.head<2>().cast<double>(), 0);
  }
  for (const auto& kinect : calibration.kinects)
    include(kinect.world_from_kinect.translation.head<2>(), 0);
  for (const auto& detection : detections) {
    include(Eigen::Vector2d(detection.x_m, detection.y_m), options.radius_m);
  }
  if (!std::isfinite(low.x())) low = high = Eigen::Vector2d::Zero();
  // The plot sits below a band for the captions, at one scale in x and y, centred.
  const Eigen::Vector2d middle = 0.5 * (low + high);
  const Eigen::Vector2d extent_m =
      (high - low + Eigen::Vector2d::Constant(2 * kTopMarginM)).cwiseMax(1.0);
  const double plot_rows = size - kTopBandPx;
  const double px_per_m = std::min(size / extent_m.x(), plot_rows / extent_m.y());
  const auto to_px = [&](double x_m, double y_m) {
    return cv::Point(cvRound(size / 2.0 + (x_m - middle.x()) * px_per_m),
                     cvRound(kTopBandPx + plot_rows / 2 - (y_m - middle.y()) * px_per_m));
  };

  cv::Mat top(size, size, CV_8UC3, cv::Scalar(30, 30, 30));
  const double shown_x_m = size / px_per_m, shown_y_m = plot_rows / px_per_m;
  const double x0 = middle.x() - shown_x_m / 2, y0 = middle.y() - shown_y_m / 2;
  const double grid_m = std::max(shown_x_m, shown_y_m) > 12 ? 2 : 1;
  const cv::Scalar label_grey(150, 150, 150);
  for (double g = std::ceil(x0 / grid_m) * grid_m; g <= x0 + shown_x_m; g += grid_m) {
    const cv::Scalar shade =
        std::abs(g) < 1e-9 ? cv::Scalar(110, 110, 110) : cv::Scalar(60, 60, 60);
    cv::line(top, to_px(g, y0), to_px(g, y0 + shown_y_m), shade, 1);
    Text(&top, std::to_string(static_cast<int>(std::lround(g))), to_px(g, y0) + cv::Point(3, -6),
         label_grey, 0.4);
  }
  for (double g = std::ceil(y0 / grid_m) * grid_m; g <= y0 + shown_y_m; g += grid_m) {
    const cv::Scalar shade =
        std::abs(g) < 1e-9 ? cv::Scalar(110, 110, 110) : cv::Scalar(60, 60, 60);
    cv::line(top, to_px(x0, g), to_px(x0 + shown_x_m, g), shade, 1);
    Text(&top, std::to_string(static_cast<int>(std::lround(g))), to_px(x0, g) + cv::Point(3, -4),
         label_grey, 0.4);
  }
  top.rowRange(0, kTopBandPx).setTo(cv::Scalar(0, 0, 0));
  for (const auto& point : points_in_world) {
    if (!point.allFinite()) continue;
    const cv::Point at = to_px(point.x(), point.y());
    if (at.x >= 0 && at.y >= kTopBandPx && at.x < size && at.y < size) {
      top.at<cv::Vec3b>(at) = cv::Vec3b(170, 170, 170);
    }
  }
  for (size_t k = 0; k < calibration.kinects.size(); ++k) {
    const Rigid3& world_from_kinect = calibration.kinects[k].world_from_kinect;
    const Eigen::Vector3d position = world_from_kinect.translation;
    const Eigen::Vector3d forward = world_from_kinect.RotationMatrix().col(2);  // camera +z
    const Eigen::Vector2d ahead = position.head<2>() + 0.5 * forward.head<2>().normalized();
    cv::line(top, to_px(position.x(), position.y()), to_px(ahead.x(), ahead.y()), kWhite, 1,
             cv::LINE_AA);
    cv::circle(top, to_px(position.x(), position.y()), 5, kWhite, cv::FILLED, cv::LINE_AA);
    Text(&top, "k" + std::to_string(k + 1), to_px(position.x(), position.y()) + cv::Point(7, -7),
         kWhite, 0.45);
  }
  for (const Detection& detection : detections) {
    const cv::Scalar colour = ScoreColour(detection.score, options.min_score);
    const cv::Point centre = to_px(detection.x_m, detection.y_m);
    cv::circle(top, centre, std::max(2, cvRound(options.radius_m * px_per_m)), colour, 2,
               cv::LINE_AA);
    const double facing_rad = detection.facing_deg * M_PI / 180.0;
    const double arrow_m = 1.4 * options.radius_m;
    cv::arrowedLine(top, centre,
                    to_px(detection.x_m + arrow_m * std::cos(facing_rad),
                          detection.y_m + arrow_m * std::sin(facing_rad)),
                    colour, 2, cv::LINE_AA, 0, 0.25);
  }
  for (const Detection& detection : detections) {  // the scores over every circle and arrow
    Text(&top, ScoreText(detection.score), to_px(detection.x_m, detection.y_m) + cv::Point(-14, 4),
         ScoreColour(detection.score, options.min_score), 0.4);
  }
  Text(&top,
       "top view: x right, y up, " + std::to_string(static_cast<int>(grid_m)) +
           " m grid, arrow = facing",
       cv::Point(6, 18), kWhite);
  return top;
}

}  // namespace

std::string PreviewOptions::Check() const {
  if (!(radius_m > 0)) return "radius_m must be positive";
  if (!(height_m > 0)) return "height_m must be positive";
  if (!(min_score < 1)) return "min_score must be below 1";
  if (top_view_px < 64 || top_view_px > 8192) return "top_view_px must be in [64, 8192]";
  return "";
}

RecordingImages::RecordingImages(std::string recording_dir, int max_cached_frames)
    : recording_dir_(std::move(recording_dir)), max_cached_frames_(std::max(1, max_cached_frames)) {
  const RecordingInfo info = ReadRecordingInfo(recording_dir_);
  kinect_count_ = info.kinect_count;
  has_oni_ = info.has_oni;
}

std::vector<KinectImage> RecordingImages::Read(const std::string& session, int frame) {
  std::vector<KinectImage> images(kinect_count_);
  if (!has_oni_) {
    for (int k = 0; k < kinect_count_; ++k) {
      PcdReadOptions read_options;
      read_options.allow_all_nan = true;
      OrganizedCloud cloud =
          ReadOrganizedPcd(SessionPcdPath(recording_dir_, session, k + 1, frame), read_options);
      images[k].width = cloud.width;
      images[k].height = cloud.height;
      // A depth-only writer stores rgb 0 (io/pcd.h): no colour, not a black room.
      if (std::any_of(cloud.rgb.begin(), cloud.rgb.end(), [](uint8_t c) { return c != 0; })) {
        images[k].rgb = std::move(cloud.rgb);
      }
    }
    return images;
  }
  const bool cached =
      session == cached_session_ && frame >= cached_first_ &&
      frame < cached_first_ + static_cast<int>(cached_.empty() ? 0 : cached_[0].size());
  if (!cached) {
    cached_.assign(kinect_count_, {});
    cached_session_ = session;
    cached_first_ = frame;
    for (int k = 0; k < kinect_count_; ++k) {
      const std::string path = SessionOniPath(recording_dir_, session, k + 1);
      OniStreamInfo stream;
      std::vector<OniFrame> frames = ReadOni(path, &stream);
      if (frame < 0 || frame >= static_cast<int>(frames.size())) {
        cached_session_.clear();
        throw Error(path + ": no frame " + std::to_string(frame) + " (it holds " +
                    std::to_string(frames.size()) + ")");
      }
      const int last = std::min(static_cast<int>(frames.size()), frame + max_cached_frames_);
      for (int f = frame; f < last; ++f) {
        KinectImage image;
        image.width = stream.width;
        image.height = stream.height;
        image.rgb = std::move(frames[f].rgb);
        cached_[k].push_back(std::move(image));
      }
    }
  }
  for (int k = 0; k < kinect_count_; ++k) images[k] = cached_[k][frame - cached_first_];
  return images;
}

std::string RenderDetectionPreview(const std::vector<OrganizedView>& views,
                                   const std::vector<KinectImage>& images,
                                   const std::vector<Eigen::Vector3f>& points_in_world,
                                   const std::vector<Detection>& detections,
                                   const Calibration& calibration, const PreviewOptions& options,
                                   const std::string& caption) {
  CYLHON_CHECK(options.Check().empty());
  CYLHON_CHECK(views.size() <= calibration.kinects.size());
  std::vector<cv::Mat> tiles;
  for (size_t k = 0; k < views.size(); ++k) {
    const KinectImage* image = k < images.size() ? &images[k] : nullptr;
    if (image != nullptr && !image->rgb.empty() &&
        (image->width != views[k].width || image->height != views[k].height ||
         image->rgb.size() != size_t(image->width) * size_t(image->height) * 3)) {
      throw Error(caption + ": kinect" + std::to_string(k + 1) + "'s RGB is " +
                  std::to_string(image->width) + "x" + std::to_string(image->height) +
                  " but its depth is " + std::to_string(views[k].width) + "x" +
                  std::to_string(views[k].height));
    }
    cv::Mat tile = KinectTile(views[k], image);
    // Farthest first, so a nearer person's cylinder is drawn over the ones behind it.
    std::vector<Detection> far_to_near = detections;
    const Eigen::Vector2d camera_xy =
        calibration.kinects[k].world_from_kinect.translation.head<2>();
    const auto distance = [&](const Detection& d) {
      return (Eigen::Vector2d(d.x_m, d.y_m) - camera_xy).norm();
    };
    std::stable_sort(
        far_to_near.begin(), far_to_near.end(),
        [&](const Detection& a, const Detection& b) { return distance(a) > distance(b); });
    for (const Detection& detection : far_to_near) {
      DrawCylinder(&tile, calibration.kinects[k], detection, options);
    }
    for (const Detection& detection : far_to_near) {  // the scores over every outline
      DrawScore(&tile, calibration.kinects[k], detection, options);
    }
    // The label last, on black, so no drawing hides it.
    const bool colour = image != nullptr && !image->rgb.empty();
    const std::string label =
        "kinect" + std::to_string(k + 1) + (colour ? " RGB" : " depth (no RGB)");
    int baseline = 0;
    const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline);
    cv::rectangle(tile, cv::Rect(0, 0, text.width + 12, 26), kBlack, cv::FILLED);
    Text(&tile, label, cv::Point(6, 18), kWhite);
    tiles.push_back(tile);
  }
  cv::Mat top = TopView(points_in_world, detections, calibration, options);
  Text(&top, caption + ": " + std::to_string(detections.size()) + " detection(s)", cv::Point(6, 38),
       kWhite);
  int rows = top.rows;
  for (const cv::Mat& tile : tiles) rows = std::max(rows, tile.rows);
  for (cv::Mat& tile : tiles) {
    if (tile.rows < rows)
      cv::copyMakeBorder(tile, tile, 0, rows - tile.rows, 0, 0, cv::BORDER_CONSTANT, kBlack);
  }
  if (top.rows < rows)
    cv::copyMakeBorder(top, top, 0, rows - top.rows, 0, 0, cv::BORDER_CONSTANT, kBlack);
  tiles.push_back(top);
  cv::Mat sheet;
  cv::hconcat(tiles, sheet);
  std::vector<uchar> png;
  if (!cv::imencode(".png", sheet, png)) throw Error(caption + ": cannot encode the preview PNG");
  return std::string(png.begin(), png.end());
}

std::string PreviewFileName(const std::string& session, int frame) {
  char name[64];
  std::snprintf(name, sizeof(name), "_f%04d.png", frame);
  return session + name;
}

}  // namespace cylhon
