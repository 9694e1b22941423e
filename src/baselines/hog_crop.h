// The HOG baseline of paper §3.3 (Table 2, HOG-SC / HOG-CC): a candidate's points are projected
// into one Kinect's registered RGB image, cropped with PCL's PersonClassifier geometry (Munaro et
// al. 2012: a box of height/0.75 by height/1.5 pixels about the projected centre of the person's
// theoretical axis), padded by replication where the box leaves the image, resized to 64×128 and
// scored with OpenCV's default people detector (linear SVM: w·x + ρ). OpenCV stays in the .cpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "io/calibration_file.h"

namespace cylhon {

/// \brief How a candidate is cropped from one Kinect's image.
struct HogCropOptions {
  int min_visible_points =
      30;                  // fewer points of the candidate projecting into the image: not visible
  double floor_z_m = 0.0;  // the floor (world z) the person's theoretical axis starts from
};

/// \brief A registered RGB image, row-major R, G, B bytes.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width × height × 3
};

/// \brief The crop of one candidate in one Kinect's image (pixels; may extend past the image).
struct CropBox {
  bool visible = false;    // enough of the candidate's points project into the image
  int visible_points = 0;  // points (of the visibility cloud) projecting into the image, in front
  int x_min = 0;           // top-left corner (px)
  int y_min = 0;
  int width = 0;            // = round(pixel_height / 1.5)
  int height = 0;           // = round(pixel_height / 0.75)
  double pixel_height = 0;  // projected height of the person's theoretical axis (bottom.v - top.v)
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // projection of the axis' middle
};

/// \brief PCL PersonClassifier::evaluate's box for a candidate: the theoretical axis runs from the
/// floor below the centroid to the candidate's top (PCL PersonCluster's tbottom / ttop); its
/// projected length gives the box height (/0.75) and width (/1.5), centred on the projection of its
/// middle (tcenter), with PCL's integer rounding.
/// \param[in] points_in_world  the candidate's cloud (its CPC cloud) giving the geometry
/// \param[in] visibility_in_world  the points that decide visibility (e.g. the part this Kinect
/// saw);
///            null: `points_in_world`
CropBox PersonCropBox(const std::vector<Eigen::Vector3f>& points_in_world,
                      const KinectCalibration& kinect,
                      const HogCropOptions& options = HogCropOptions(),
                      const std::vector<Eigen::Vector3f>* visibility_in_world = nullptr);

/// \brief The box's pixels, replicating the image's border where the box leaves it, resized to
/// width × height (default the HOG window 64×128). Returned as an RgbImage.
RgbImage CropWithReplication(const RgbImage& image, const CropBox& box, int width = 64,
                             int height = 128);

/// \brief OpenCV HOGDescriptor::getDefaultPeopleDetector()'s score w·x + ρ of a 64×128 window
/// (Dalal & Triggs descriptor of the whole window); positive means "person".
double HogPeopleScore(const RgbImage& window_64x128);

/// \brief PersonCropBox + CropWithReplication + HogPeopleScore; NaN when the box is not visible or
/// empty.
double HogCandidateScore(const RgbImage& image, const CropBox& box);

}  // namespace cylhon
