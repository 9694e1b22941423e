// A PNG sheet of scenes where the methods disagree (like the paper's Fig. 12): one row per scene,
// one panel per method/Kinect, each an RGB image with the method's detections drawn as boxes —
// green for a true detection, red for a false one. OpenCV stays in scene_sheet.cpp.
#pragma once

#include <string>
#include <vector>

#include "baselines/hog_crop.h"

namespace cylhon {

/// \brief One detection drawn on a panel.
struct SheetBox {
  CropBox box;           // pixels of the panel's image
  bool correct = false;  // green (a person) or red (not a person)
};

/// \brief One panel: an image, its detections and a caption drawn at the top.
struct SheetPanel {
  RgbImage image;
  std::vector<SheetBox> boxes;
  std::string caption;
};

/// \brief Draws rows × panels (each scaled to panel_width, aspect kept) and writes a PNG
/// atomically. Throws cylhon::Error naming `path` when encoding or writing fails.
void WriteSheetPng(const std::string& path, const std::vector<std::vector<SheetPanel>>& rows,
                   int panel_width = 320);

}  // namespace cylhon
