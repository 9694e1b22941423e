#include "descriptor/polyhedron.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace cylhon {
namespace {

// Face centres of a regular polyhedron are the vertices of its dual (up to scale).
std::vector<Eigen::Vector3d> FaceDirections(PolyhedronKind kind) {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;  // golden ratio
  std::vector<Eigen::Vector3d> directions;
  switch (kind) {
    case PolyhedronKind::kTetrahedron:  // dual: a tetrahedron
      directions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
      break;
    case PolyhedronKind::kCube:  // dual: an octahedron
      directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
      break;
    case PolyhedronKind::kOctahedron:  // dual: a cube
      for (int sx : {1, -1})
        for (int sy : {1, -1})
          for (int sz : {1, -1}) directions.emplace_back(sx, sy, sz);
      break;
    case PolyhedronKind::kDodecahedron:  // dual: an icosahedron (0, ±1, ±φ) and cyclic permutations
      for (int a : {1, -1})
        for (int b : {1, -1}) {
          directions.emplace_back(0, a, b * phi);
          directions.emplace_back(a, b * phi, 0);
          directions.emplace_back(b * phi, 0, a);
        }
      break;
    case PolyhedronKind::kIcosahedron:  // dual: a dodecahedron (±1, ±1, ±1), (0, ±1/φ, ±φ), cyclic
      for (int sx : {1, -1})
        for (int sy : {1, -1})
          for (int sz : {1, -1}) directions.emplace_back(sx, sy, sz);
      for (int a : {1, -1})
        for (int b : {1, -1}) {
          directions.emplace_back(0, a / phi, b * phi);
          directions.emplace_back(a / phi, b * phi, 0);
          directions.emplace_back(b * phi, 0, a / phi);
        }
      break;
  }
  return directions;
}

}  // namespace

Polyhedron MakePolyhedron(PolyhedronKind kind) {
  Polyhedron polyhedron;
  polyhedron.kind = kind;
  const std::vector<Eigen::Vector3d> directions = FaceDirections(kind);
  double max_cos = -1.0;  // neighbouring faces are the closest pairs of face normals
  for (size_t i = 0; i < directions.size(); ++i) {
    for (size_t j = i + 1; j < directions.size(); ++j) {
      max_cos = std::max(max_cos, directions[i].normalized().dot(directions[j].normalized()));
    }
  }
  for (const Eigen::Vector3d& direction : directions) {
    polyhedron.face_normals.push_back(direction.normalized().cast<float>());
  }
  polyhedron.neighbour_cos = static_cast<float>(max_cos);
  return polyhedron;
}

std::string PolyhedronName(PolyhedronKind kind) {
  switch (kind) {
    case PolyhedronKind::kTetrahedron:
      return "tetrahedron";
    case PolyhedronKind::kCube:
      return "cube";
    case PolyhedronKind::kOctahedron:
      return "octahedron";
    case PolyhedronKind::kDodecahedron:
      return "dodecahedron";
    case PolyhedronKind::kIcosahedron:
      return "icosahedron";
  }
  return "?";
}

void QuantiseNormal(const Polyhedron& polyhedron, bool klaser_threshold,
                    const Eigen::Vector3f& normal, float* bins) {
  const int faces = polyhedron.faces();
  if (!normal.allFinite()) {
    std::fill(bins, bins + faces, 0.0f);
    return;
  }
  // eq. 5: the positive part of the projection on each face normal.
  for (int f = 0; f < faces; ++f) bins[f] = std::max(0.0f, normal.dot(polyhedron.face_normals[f]));
  if (!klaser_threshold || polyhedron.neighbour_cos <= 0) return;
  // Kläser et al. 2008: keep only the dominant bins, then restore the vector's length.
  const float length = normal.norm();
  const float threshold = polyhedron.neighbour_cos * length;
  double squared = 0;
  for (int f = 0; f < faces; ++f) {
    bins[f] = std::max(0.0f, bins[f] - threshold);
    squared += double(bins[f]) * bins[f];
  }
  if (squared <= 0) return;  // cannot happen for a regular polyhedron and a non-zero normal
  const float scale = static_cast<float>(length / std::sqrt(squared));
  for (int f = 0; f < faces; ++f) bins[f] *= scale;
}

}  // namespace cylhon
