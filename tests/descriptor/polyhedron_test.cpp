#include "descriptor/polyhedron.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/rng.h"

namespace cylhon {
namespace {

struct Expected {
  PolyhedronKind kind;
  int faces;
  int neighbours;  // faces sharing an edge with each face
};
const Expected kAll[] = {{PolyhedronKind::kTetrahedron, 4, 3},
                         {PolyhedronKind::kCube, 6, 4},
                         {PolyhedronKind::kOctahedron, 8, 3},
                         {PolyhedronKind::kDodecahedron, 12, 5},
                         {PolyhedronKind::kIcosahedron, 20, 3}};

TEST(Polyhedron, EachIsRegularWithUnitFaceNormals) {
  for (const Expected& expected : kAll) {
    const Polyhedron polyhedron = MakePolyhedron(expected.kind);
    SCOPED_TRACE(PolyhedronName(expected.kind));
    ASSERT_EQ(polyhedron.faces(), expected.faces);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int f = 0; f < polyhedron.faces(); ++f) {
      const Eigen::Vector3f& normal = polyhedron.face_normals[f];
      EXPECT_NEAR(normal.norm(), 1.0, 1e-6);
      sum += normal.cast<double>();
      // Every face has the same number of neighbours, all at the same angle (neighbour_cos), and
      // no other face closer.
      int neighbours = 0;
      for (int g = 0; g < polyhedron.faces(); ++g) {
        if (g == f) continue;
        const float cos_fg = normal.dot(polyhedron.face_normals[g]);
        EXPECT_LE(cos_fg, polyhedron.neighbour_cos + 1e-6);
        if (std::abs(cos_fg - polyhedron.neighbour_cos) < 1e-5) ++neighbours;
      }
      EXPECT_EQ(neighbours, expected.neighbours) << "face " << f;
    }
    EXPECT_NEAR(sum.norm(), 0.0, 1e-5);  // centred: the faces balance
  }
}

TEST(Polyhedron, Eq5KeepsOnlyPositiveProjections) {
  Rng rng(7);
  std::normal_distribution<float> gauss;
  for (const Expected& expected : kAll) {
    const Polyhedron polyhedron = MakePolyhedron(expected.kind);
    std::vector<float> bins(polyhedron.faces());
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::Vector3f normal =
          Eigen::Vector3f(gauss(rng), gauss(rng), gauss(rng)).normalized();
      QuantiseNormal(polyhedron, false, normal, bins.data());
      int positive = 0;
      for (int f = 0; f < polyhedron.faces(); ++f) {
        const float projection = normal.dot(polyhedron.face_normals[f]);
        EXPECT_FLOAT_EQ(bins[f], projection > 0 ? projection : 0.0f);
        positive += bins[f] > 0;
      }
      EXPECT_GE(positive, 1);
    }
  }
}

TEST(Polyhedron, KlaserThresholdKeepsTheNormalsLengthAndTheNearestFace) {
  Rng rng(8);
  std::normal_distribution<float> gauss;
  for (const Expected& expected : kAll) {
    const Polyhedron polyhedron = MakePolyhedron(expected.kind);
    std::vector<float> plain(polyhedron.faces()), thresholded(polyhedron.faces());
    for (int trial = 0; trial < 100; ++trial) {
      const float length = 0.5f + 1.5f * std::abs(gauss(rng));
      const Eigen::Vector3f normal =
          length * Eigen::Vector3f(gauss(rng), gauss(rng), gauss(rng)).normalized();
      QuantiseNormal(polyhedron, false, normal, plain.data());
      QuantiseNormal(polyhedron, true, normal, thresholded.data());
      if (polyhedron.neighbour_cos <=
          0) {  // tetrahedron, cube: eq. 5 already clips at the threshold
        for (int f = 0; f < polyhedron.faces(); ++f) EXPECT_FLOAT_EQ(thresholded[f], plain[f]);
        continue;
      }
      double squared = 0;
      int nearest = 0;
      for (int f = 0; f < polyhedron.faces(); ++f) {
        squared += double(thresholded[f]) * thresholded[f];
        if (plain[f] > plain[nearest]) nearest = f;
        // A bin survives only where the projection exceeds the neighbouring-face cosine.
        if (plain[f] <= polyhedron.neighbour_cos * length) {
          EXPECT_EQ(thresholded[f], 0.0f);
        }
      }
      EXPECT_NEAR(std::sqrt(squared), length, 1e-4 * length);
      EXPECT_GT(thresholded[nearest], 0.0f);
    }
  }
}

TEST(Polyhedron, NonFiniteNormalGivesZeros) {
  const Polyhedron polyhedron = MakePolyhedron(PolyhedronKind::kIcosahedron);
  std::vector<float> bins(polyhedron.faces(), 5.0f);
  QuantiseNormal(polyhedron, true, Eigen::Vector3f(NAN, 0, 1), bins.data());
  for (float bin : bins) EXPECT_EQ(bin, 0.0f);
}

}  // namespace
}  // namespace cylhon
