// The cylindrical subdivision into blocks (paper §2.2, Fig. 4; after Gond et al. 2008).
//
// Cylinder frame: origin on the floor (z = 0) below the candidate's centroid, z up along the axis,
// x towards the hypothesised front (azimuth 0), azimuth counter-clockwise about +z.
// Blocks are shell sectors: radial rings × azimuth sectors × axial sections. Block order (eq. 8):
//   block = (axial * azimuth_cuts + azimuth) * radial_cuts + radial
// with axial 0 at the floor, azimuth 0 starting at the hypothesised front, radial 0 at the axis.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

namespace cylhon {

/// \brief Index arithmetic of the cylinder's blocks; all lengths in metres, angles in radians.
struct CylinderGrid {
  double height_m = 2.0;          // axial extent from the floor
  double radius_m = 0.5;          // outer radius
  int radial_cuts = 5;            // rings
  int azimuth_cuts = 8;           // sectors
  int axial_cuts = 8;             // sections
  bool equal_area_rings = false;  // ring boundaries at R·sqrt(k/n) (equal area) instead of R·k/n

  int blocks() const { return radial_cuts * azimuth_cuts * axial_cuts; }

  /// \brief Ring of a point at squared distance `radius_squared_m2` from the axis, or -1 outside.
  int RadialIndex(double radius_squared_m2) const;
  /// \brief Section of height `z_m` above the floor, or -1 below the floor or above the top.
  int AxialIndex(double z_m) const;
  /// \brief Sector of azimuth `azimuth_rad` (any real value; wrapped into [0, 2π)).
  int AzimuthIndex(double azimuth_rad) const;
  /// \brief eq. 8 block order (see the file comment).
  int BlockIndex(int radial, int azimuth, int axial) const {
    return (axial * azimuth_cuts + azimuth) * radial_cuts + radial;
  }
  double sector_rad() const;
};

// Inline: called once per point per candidate.
inline int CylinderGrid::RadialIndex(double radius_squared_m2) const {
  const double outer_squared = radius_m * radius_m;
  if (!(radius_squared_m2 <= outer_squared)) return -1;  // also refuses NaN
  // Equal width: ring k spans [R k/n, R (k+1)/n). Equal area: [R sqrt(k/n), R sqrt((k+1)/n)),
  // i.e. equal steps in r².
  const double fraction = equal_area_rings ? radius_squared_m2 / outer_squared
                                           : std::sqrt(radius_squared_m2) / radius_m;
  return std::min(static_cast<int>(fraction * radial_cuts), radial_cuts - 1);
}

inline int CylinderGrid::AxialIndex(double z_m) const {
  if (!(z_m >= 0.0 && z_m <= height_m)) return -1;
  return std::min(static_cast<int>(z_m / height_m * axial_cuts), axial_cuts - 1);
}

inline int CylinderGrid::AzimuthIndex(double azimuth_rad) const {
  double turns = azimuth_rad / (2.0 * M_PI);
  turns -= std::floor(turns);  // [0, 1]; 1 only by rounding
  return std::min(static_cast<int>(turns * azimuth_cuts), azimuth_cuts - 1);
}

/// \brief The block order, in words, for the descriptor store's attributes.
std::string BlockOrderText();

}  // namespace cylhon
