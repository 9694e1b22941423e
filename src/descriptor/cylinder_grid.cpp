#include "descriptor/cylinder_grid.h"

#include <cmath>

namespace cylhon {

double CylinderGrid::sector_rad() const { return 2.0 * M_PI / azimuth_cuts; }

std::string BlockOrderText() {
  return "value index = block * faces + face; block = (axial * azimuth_cuts + azimuth) * "
         "radial_cuts + "
         "radial; axial 0 at the floor (z = 0) upwards, azimuth 0 starting at the hypothesised "
         "front "
         "and counter-clockwise about +z, radial 0 at the axis; face = polyhedron face order";
}

}  // namespace cylhon
