// Regular polyhedra for 3D orientation quantisation (Kläser et al. 2008; paper §2.2, Fig. 6–7).
// Each face is one histogram bin; its normal is the unit vector from the polyhedron's centre to the
// face centre. The polyhedron's orientation is fixed in the cylinder frame (x = hypothesised front,
// z = up), so the same face always means the same direction relative to the hypothesised front.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace cylhon {

/// \brief The five Platonic solids; the number is the histogram's bin count.
enum class PolyhedronKind { kTetrahedron, kCube, kOctahedron, kDodecahedron, kIcosahedron };

/// \brief The faces of one regular polyhedron centred on the origin.
struct Polyhedron {
  PolyhedronKind kind = PolyhedronKind::kOctahedron;
  std::vector<Eigen::Vector3f> face_normals;  // unit, centre -> face centre, in the cylinder frame
  float neighbour_cos = 0;  // cosine of the angle between the normals of two neighbouring faces

  int faces() const { return static_cast<int>(face_normals.size()); }
};

/// \brief The polyhedron of `kind`: 4, 6, 8, 12 or 20 unit face normals (the dual's vertices).
Polyhedron MakePolyhedron(PolyhedronKind kind);

/// \brief "tetrahedron", "cube", "octahedron", "dodecahedron", "icosahedron".
std::string PolyhedronName(PolyhedronKind kind);

/// \brief Quantises one normal (expressed in the polyhedron's frame) into `bins[0 .. faces)`.
/// eq. 5: bins[f] = max(0, n · n_f). With `klaser_threshold` (Kläser et al. 2008): subtract
/// neighbour_cos · |n| from every projection (when that cosine is positive), clip at zero, and
/// rescale the thresholded vector q to the normal's length, |q|_2 = |n|_2. Non-finite normals give
/// zeros.
void QuantiseNormal(const Polyhedron& polyhedron, bool klaser_threshold,
                    const Eigen::Vector3f& normal, float* bins);

}  // namespace cylhon
