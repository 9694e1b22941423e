#include "io/preview.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/calibration_file.h"
#include "io/oni.h"
#include "io/recording.h"

namespace cylhon {
namespace {

constexpr int kTile = 320;           // each image is shown at 320 px wide
constexpr double kTopViewSizeM = 7;  // the top view covers 7 m × 7 m around the world origin

cv::Mat DepthTile(const OniFrame& frame, int width, int height) {
  cv::Mat depth(height, width, CV_16U, const_cast<uint16_t*>(frame.depth_mm.data()));
  cv::Mat scaled;
  depth.convertTo(scaled, CV_8U, 255.0 / 4500.0);
  cv::Mat coloured;
  cv::applyColorMap(scaled, coloured, cv::COLORMAP_JET);
  coloured.setTo(cv::Scalar(0, 0, 0), depth == 0);
  return coloured;
}

cv::Mat RgbTile(const OniFrame& frame, int width, int height) {
  if (frame.rgb.empty()) return cv::Mat(height, width, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::Mat rgb(height, width, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat Fit(const cv::Mat& image) {
  cv::Mat out;
  cv::resize(image, out, cv::Size(kTile, kTile * image.rows / image.cols), 0, 0, cv::INTER_AREA);
  return out;
}

void Label(cv::Mat* image, const std::string& text) {
  cv::putText(*image, text, cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
}

}  // namespace

void WriteRecordingPreview(const std::string& recording_dir, const std::string& session_in, int frame,
                           const std::string& png_path) {
  const RecordingInfo info = ReadRecordingInfo(recording_dir);
  const std::string session = session_in.empty() ? info.sessions.front() : session_in;
  if (std::find(info.sessions.begin(), info.sessions.end(), session) == info.sessions.end()) {
    throw Error(RecordingIniPath(recording_dir) + ": no session '" + session + "'");
  }
  const std::string refined = recording_dir + "/calibration.yml";
  const std::string calibration_path =
      std::filesystem::exists(refined) ? refined : recording_dir + "/calibration_initial.yml";
  const Calibration calibration = ReadCalibration(calibration_path);
  CheckKinectCount(calibration, info.kinect_count, calibration_path);

  std::vector<cv::Mat> columns;
  const int top_px = kTile * 2 / 3 * 2;
  cv::Mat top(top_px, top_px, CV_8UC3, cv::Scalar(25, 25, 25));
  const double px_per_m = top_px / kTopViewSizeM;
  for (int kinect = 1; kinect <= info.kinect_count; ++kinect) {
    const std::string path = SessionOniPath(recording_dir, session, kinect);
    OniStreamInfo stream;
    const std::vector<OniFrame> frames = ReadOni(path, &stream);
    if (frame < 0 || frame >= static_cast<int>(frames.size())) {
      throw Error(path + ": no frame " + std::to_string(frame) + " (it holds " + std::to_string(frames.size()) + ")");
    }
    const OniFrame& shown = frames[frame];
    cv::Mat depth = Fit(DepthTile(shown, stream.width, stream.height));
    cv::Mat rgb = Fit(RgbTile(shown, stream.width, stream.height));
    Label(&depth, "kinect" + std::to_string(kinect) + " depth");
    Label(&rgb, "kinect" + std::to_string(kinect) + " RGB");
    cv::Mat column;
    cv::vconcat(depth, rgb, column);
    columns.push_back(column);
    const KinectCalibration& kinect_calibration = calibration.kinects[kinect - 1];
    const Eigen::Vector3d kinect_in_world = kinect_calibration.world_from_kinect.translation;
    cv::circle(top, cv::Point(static_cast<int>(top_px / 2 + kinect_in_world.x() * px_per_m),
                              static_cast<int>(top_px / 2 - kinect_in_world.y() * px_per_m)),
               5, cv::Scalar(255, 255, 255), cv::FILLED);
    // Top view (eq. 3 then eq. 4): every 2nd pixel into the world, coloured by height.
    for (int v = 0; v < stream.height; v += 2) {
      for (int u = 0; u < stream.width; u += 2) {
        const uint16_t depth_mm = shown.depth_mm[static_cast<size_t>(v) * stream.width + u];
        if (depth_mm == 0) continue;
        const Eigen::Vector3d point_in_world =
            kinect_calibration.world_from_kinect * kinect_calibration.intrinsics.BackProject(u, v, depth_mm / 1000.0);
        const int x = static_cast<int>(top_px / 2 + point_in_world.x() * px_per_m);
        const int y = static_cast<int>(top_px / 2 - point_in_world.y() * px_per_m);
        if (x < 0 || y < 0 || x >= top_px || y >= top_px || point_in_world.z() < 0.15) continue;  // the floor, give or take a coarse calibration
        const double height = std::clamp(point_in_world.z() / 2.0, 0.0, 1.0);
        top.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(255 * (1 - height)), 80, static_cast<uchar>(255 * height));
      }
    }
  }
  Label(&top, "top view (" + std::filesystem::path(calibration_path).filename().string() + "), " + session +
                  "/" + std::to_string(frame));
  cv::Mat sheet;
  cv::hconcat(columns, sheet);
  cv::Mat top_fitted(sheet.rows, top.cols * sheet.rows / top.rows, CV_8UC3);
  cv::resize(top, top_fitted, top_fitted.size(), 0, 0, cv::INTER_NEAREST);
  cv::hconcat(sheet, top_fitted, sheet);
  std::vector<uchar> png;
  if (!cv::imencode(".png", sheet, png)) throw Error(png_path + ": cannot encode the preview");
  WriteTextFileAtomically(png_path, std::string(png.begin(), png.end()));
}

}  // namespace cylhon
