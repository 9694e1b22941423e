#include "baselines/scene_sheet.h"

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace cylhon {

void WriteSheetPng(const std::string& path, const std::vector<std::vector<SheetPanel>>& rows,
                   int panel_width) {
  if (rows.empty()) throw Error(path + ": no scenes to draw");
  size_t columns = 0;
  int panel_height = 0;
  for (const auto& row : rows) {
    columns = std::max(columns, row.size());
    for (const auto& panel : row) {
      if (panel.image.width > 0) {
        panel_height = std::max(panel_height, panel_width * panel.image.height / panel.image.width);
      }
    }
  }
  if (columns == 0 || panel_height == 0) throw Error(path + ": no images to draw");
  cv::Mat sheet(int(rows.size()) * panel_height, int(columns) * panel_width, CV_8UC3,
                cv::Scalar(255, 255, 255));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < rows[r].size(); ++c) {
      const SheetPanel& panel = rows[r][c];
      if (panel.image.width <= 0 ||
          panel.image.rgb.size() != size_t(panel.image.width) * panel.image.height * 3) {
        continue;
      }
      const cv::Mat rgb(panel.image.height, panel.image.width, CV_8UC3,
                        const_cast<uint8_t*>(panel.image.rgb.data()));
      cv::Mat bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      for (const SheetBox& drawn : panel.boxes) {
        const cv::Scalar colour = drawn.correct ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 230);
        cv::rectangle(bgr,
                      cv::Rect(drawn.box.x_min, drawn.box.y_min, drawn.box.width, drawn.box.height),
                      colour, 4);
      }
      const double scale = double(panel_width) / panel.image.width;
      cv::Mat small;
      cv::resize(bgr, small, cv::Size(panel_width, int(panel.image.height * scale)), 0, 0,
                 cv::INTER_AREA);
      cv::putText(small, panel.caption, cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(0, 0, 0), 3);
      cv::putText(small, panel.caption, cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(255, 255, 255), 1);
      const int height = std::min(small.rows, panel_height);
      small(cv::Rect(0, 0, panel_width, height))
          .copyTo(
              sheet(cv::Rect(int(c) * panel_width, int(r) * panel_height, panel_width, height)));
    }
  }
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", sheet, png)) throw Error(path + ": PNG encoding failed");
  WriteTextFileAtomically(path, std::string(png.begin(), png.end()));
}

}  // namespace cylhon
