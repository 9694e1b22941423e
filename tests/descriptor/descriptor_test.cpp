#include "descriptor/descriptor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "descriptor/former_kernel.h"
#include "descriptor/random_cloud.h"
#include "descriptor/reference.h"

namespace cylhon {
namespace {

using testing::Cloud;
using testing::RandomCloud;
using testing::RotatedAboutVertical;

std::vector<float> Fast(const DescriptorOptions& options, const Cloud& cloud,
                        double hypothesis_deg) {
  const CylHon describer(options);
  return describer.Describe(describer.Prepare(cloud.points_in_world, cloud.normals_in_world),
                            hypothesis_deg);
}

void ExpectNear(const std::vector<float>& a, const std::vector<float>& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  int differing = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > tolerance && ++differing <= 5) {
      ADD_FAILURE() << "value " << i << ": " << a[i] << " vs " << b[i];
    }
  }
  EXPECT_EQ(differing, 0);
}

std::vector<DescriptorOptions> VariedOptions() {
  std::vector<DescriptorOptions> all;
  for (PolyhedronKind kind :
       {PolyhedronKind::kTetrahedron, PolyhedronKind::kCube, PolyhedronKind::kOctahedron,
        PolyhedronKind::kDodecahedron, PolyhedronKind::kIcosahedron}) {
    for (int variant = 0; variant < 2; ++variant) {
      DescriptorOptions options;
      options.polyhedron = kind;
      options.klaser_threshold = variant == 1;
      options.equal_area_rings = variant == 1;
      if (variant == 1) {  // a non-default grid too
        options.radial_cuts = 3;
        options.azimuth_cuts = 6;
        options.axial_cuts = 5;
        options.radius_m = 0.4;
        options.height_m = 1.8;
      }
      all.push_back(options);
    }
  }
  return all;
}

TEST(Descriptor, Table1DefaultsGive2560Values) {
  const DescriptorOptions options;
  EXPECT_EQ(options.grid().blocks(), 320);
  EXPECT_EQ(options.faces(), 8);
  EXPECT_EQ(options.dimension(), 2560);
  EXPECT_EQ(CylHon(options).dimension(), 2560);
  const DescriptorOptions parsed =
      DescriptorOptionsBinding().Parse(Config::FromText("[descriptor]\n", "empty.ini"));
  EXPECT_EQ(parsed.dimension(), 2560);
  EXPECT_EQ(parsed.hypotheses, 4);
  EXPECT_EQ(HypothesisAngles(parsed), (std::vector<double>{0, 90, 180, 270}));
}

TEST(Descriptor, FastEqualsReference) {
  int seed = 100;
  for (const DescriptorOptions& options : VariedOptions()) {
    SCOPED_TRACE(PolyhedronName(options.polyhedron) + (options.klaser_threshold ? " klaser" : ""));
    const Cloud cloud = RandomCloud(seed++, 3000);
    const CylHon describer(options);
    const PreparedCloud prepared = describer.Prepare(cloud.points_in_world, cloud.normals_in_world);
    for (double hypothesis_deg : {0.0, 37.5, 90.0, 211.3, -45.0, 359.9}) {
      ExpectNear(describer.Describe(prepared, hypothesis_deg),
                 ReferenceDescriptor(options, cloud.points_in_world, cloud.normals_in_world,
                                     hypothesis_deg),
                 1e-5);
    }
  }
}

// Every polyhedron, Kläser's threshold on and off, equal-width and equal-area rings, and 1, 4, 7
// and 8 hypotheses (plus angles off the even spacing), on a random cloud with points added on the
// sector boundaries of each hypothesis (where a rounding difference would change the block).
struct PropertyCase {
  DescriptorOptions options;
  std::vector<double> hypotheses_deg;
  std::string name;
};

std::vector<PropertyCase> PropertyCases() {
  std::vector<PropertyCase> cases;
  for (PolyhedronKind kind :
       {PolyhedronKind::kTetrahedron, PolyhedronKind::kCube, PolyhedronKind::kOctahedron,
        PolyhedronKind::kDodecahedron, PolyhedronKind::kIcosahedron}) {
    for (bool klaser : {false, true}) {
      for (bool equal_area : {false, true}) {
        for (int hypotheses : {1, 4, 7, 8}) {
          PropertyCase c;
          c.options.polyhedron = kind;
          c.options.klaser_threshold = klaser;
          c.options.equal_area_rings = equal_area;
          c.options.hypotheses = hypotheses;
          if (equal_area) c.options.azimuth_cuts = 6;  // a non-default grid too
          c.hypotheses_deg = HypothesisAngles(c.options);
          if (hypotheses == 7)
            c.hypotheses_deg.insert(c.hypotheses_deg.end(), {-45.0, 359.9, 37.5});
          c.name = PolyhedronName(kind) + (klaser ? " klaser" : "") +
                   (equal_area ? " equal-area" : "") + " " + std::to_string(hypotheses) + " hyp";
          cases.push_back(c);
        }
      }
    }
  }
  return cases;
}

Cloud CloudWithBoundaryPoints(uint64_t seed, const PropertyCase& c) {
  Cloud cloud = RandomCloud(seed, 3000);
  const Eigen::Vector2d axis = CylinderAxisXY(cloud.points_in_world, cloud.normals_in_world);
  const double sector_deg = 360.0 / c.options.azimuth_cuts;
  for (double hypothesis_deg : c.hypotheses_deg) {
    for (int s = 0; s < c.options.azimuth_cuts; ++s) {
      const double azimuth = (hypothesis_deg + s * sector_deg) * M_PI / 180.0;
      cloud.points_in_world.emplace_back(static_cast<float>(axis.x() + 0.2 * std::cos(azimuth)),
                                         static_cast<float>(axis.y() + 0.2 * std::sin(azimuth)),
                                         1.0f);
      cloud.normals_in_world.push_back(Eigen::Vector3f(0.6f, -0.48f, 0.64f));
    }
  }
  // Points and normals that are not finite (ignored and counted).
  const Eigen::Vector3f good_point = cloud.points_in_world[0], good_normal(0, 0, 1);
  for (float bad : {NAN, INFINITY, -INFINITY}) {
    for (int coordinate = 0; coordinate < 3; ++coordinate) {
      Eigen::Vector3f point = good_point, normal = good_normal;
      point[coordinate] = bad;
      cloud.points_in_world.push_back(point);
      cloud.normals_in_world.push_back(good_normal);
      normal[coordinate] = bad;
      cloud.points_in_world.push_back(good_point);
      cloud.normals_in_world.push_back(normal);
    }
  }
  return cloud;  // the added points move the centroid a little: they are near, not on, boundaries
}

TEST(Descriptor, DescribeAllIsBitIdenticalToTheFormerKernel) {
  int seed = 600;
  for (const PropertyCase& c : PropertyCases()) {
    SCOPED_TRACE(c.name);
    const Cloud cloud = CloudWithBoundaryPoints(seed++, c);
    const CylHon describer(c.options);
    const PreparedCloud prepared = describer.Prepare(cloud.points_in_world, cloud.normals_in_world);
    const Eigen::Vector2d axis = CylinderAxisXY(cloud.points_in_world, cloud.normals_in_world);
    EXPECT_EQ(prepared.axis_xy, axis);  // bit for bit
    EXPECT_EQ(prepared.points_invalid, 18);
    EXPECT_EQ(prepared.points_inside + prepared.points_outside + prepared.points_invalid,
              static_cast<int>(cloud.points_in_world.size()));
    // The scan's PrepareAt, at an axis off the centroid.
    const Eigen::Vector2d shifted = axis + Eigen::Vector2d(0.07, -0.03);
    PreparedCloud prepared_at;
    describer.PrepareAt(cloud.points_in_world, cloud.normals_in_world, shifted, &prepared_at);
    const size_t d = describer.dimension();
    std::vector<float> rows(c.hypotheses_deg.size() * d), rows_at(rows.size());
    describer.DescribeAll(prepared, c.hypotheses_deg, rows.data());
    describer.DescribeAll(prepared_at, c.hypotheses_deg, rows_at.data());
    for (size_t k = 0; k < c.hypotheses_deg.size(); ++k) {
      const std::vector<float> former = testing::FormerDescriptor(
          c.options, cloud.points_in_world, cloud.normals_in_world, c.hypotheses_deg[k]);
      EXPECT_EQ(std::memcmp(rows.data() + k * d, former.data(), d * sizeof(float)), 0)
          << "hypothesis " << c.hypotheses_deg[k];
      const std::vector<float> one = describer.Describe(prepared, c.hypotheses_deg[k]);
      EXPECT_EQ(std::memcmp(one.data(), former.data(), d * sizeof(float)), 0)
          << "hypothesis " << c.hypotheses_deg[k];
      const std::vector<float> former_at = testing::FormerDescriptor(
          c.options, cloud.points_in_world, cloud.normals_in_world, c.hypotheses_deg[k], &shifted);
      EXPECT_EQ(std::memcmp(rows_at.data() + k * d, former_at.data(), d * sizeof(float)), 0)
          << "PrepareAt, hypothesis " << c.hypotheses_deg[k];
    }
  }
}

TEST(Descriptor, DescribeAllIsWithinRoundingOfTheReference) {
  // Not bit for bit: the fast kernel sums bins in float and takes the azimuth once in the world
  // frame, the reference sums in double and rotates every point. Observed: at most ~1e-7.
  int seed = 700;
  double worst = 0;
  for (const PropertyCase& c : PropertyCases()) {
    SCOPED_TRACE(c.name);
    const Cloud cloud = RandomCloud(seed++, 3000);
    const CylHon describer(c.options);
    const PreparedCloud prepared = describer.Prepare(cloud.points_in_world, cloud.normals_in_world);
    const size_t d = describer.dimension();
    std::vector<float> rows(c.hypotheses_deg.size() * d);
    describer.DescribeAll(prepared, c.hypotheses_deg, rows.data());
    for (size_t k = 0; k < c.hypotheses_deg.size(); ++k) {
      const std::vector<float> reference = ReferenceDescriptor(
          c.options, cloud.points_in_world, cloud.normals_in_world, c.hypotheses_deg[k]);
      const std::vector<float> fast(rows.begin() + k * d, rows.begin() + (k + 1) * d);
      ExpectNear(fast, reference, 1e-5);
      for (size_t i = 0; i < d; ++i)
        worst = std::max(worst, double(std::abs(fast[i] - reference[i])));
    }
  }
  std::printf("largest |DescribeAll - ReferenceDescriptor|: %.3g\n", worst);
}

TEST(Descriptor, RotatingCloudAndHypothesisTogetherChangesNothing) {
  int seed = 200;
  for (const DescriptorOptions& options : VariedOptions()) {
    const Cloud cloud = RandomCloud(seed++, 3000);
    const Eigen::Vector2d axis = CylinderAxisXY(cloud.points_in_world, cloud.normals_in_world);
    const double sector_deg = 360.0 / options.azimuth_cuts;
    // One sector (the property the descriptor promises), several sectors, and an arbitrary angle.
    for (double angle_deg : {sector_deg, 3 * sector_deg, -sector_deg, 23.7}) {
      SCOPED_TRACE(PolyhedronName(options.polyhedron) + " angle " + std::to_string(angle_deg));
      const Cloud rotated = RotatedAboutVertical(cloud, angle_deg, axis.x(), axis.y());
      for (double hypothesis_deg : {0.0, 90.0, 13.0}) {
        ExpectNear(Fast(options, cloud, hypothesis_deg),
                   Fast(options, rotated, hypothesis_deg + angle_deg), 1e-6);
      }
    }
  }
}

TEST(Descriptor, TranslationOnTheFloorChangesNothing) {
  int seed = 300;
  for (const DescriptorOptions& options : VariedOptions()) {
    const Cloud cloud = RandomCloud(seed++, 3000);
    for (const Eigen::Vector3f& shift :
         {Eigen::Vector3f(1.5f, -0.25f, 0), Eigen::Vector3f(-2.0f, 3.0f, 0)}) {
      Cloud moved = cloud;
      for (auto& point : moved.points_in_world) point += shift;
      for (double hypothesis_deg : {0.0, 135.0}) {
        ExpectNear(Fast(options, cloud, hypothesis_deg), Fast(options, moved, hypothesis_deg),
                   1e-6);
      }
    }
  }
}

TEST(Descriptor, EveryBlockSumsToOneOrZero) {
  int seed = 400;
  for (const DescriptorOptions& options : VariedOptions()) {
    // A small cloud leaves many blocks empty; a large one fills most.
    for (int count : {40, 4000}) {
      const std::vector<float> descriptor = Fast(options, RandomCloud(seed++, count), 77.0);
      const int faces = options.faces();
      int empty = 0, full = 0;
      for (int block = 0; block < options.grid().blocks(); ++block) {
        double sum = 0;
        for (int f = 0; f < faces; ++f) {
          const float value = descriptor[size_t(block) * faces + f];
          EXPECT_GE(value, 0.0f);
          sum += value;
        }
        if (sum == 0) {
          ++empty;
        } else {
          ++full;
          EXPECT_NEAR(sum, 1.0, 1e-5) << "block " << block;
        }
      }
      EXPECT_GT(full, 0);
      if (count == 40) {
        EXPECT_GT(empty, 0);
      }
    }
  }
}

TEST(Descriptor, NormalsEqualToAFaceNormalVoteOnlyWhereEq5Says) {
  for (DescriptorOptions options : VariedOptions()) {
    options.klaser_threshold = false;
    const Polyhedron polyhedron = MakePolyhedron(options.polyhedron);
    const int faces = polyhedron.faces();
    for (int face = 0; face < faces; ++face) {
      for (double hypothesis_deg : {0.0, 250.0}) {
        // Every normal is face `face` expressed in the cylinder frame of this hypothesis.
        Cloud cloud = RandomCloud(500 + face, 500);
        const Eigen::Matrix3f world_from_cylinder =
            Eigen::AngleAxisf(float(hypothesis_deg * M_PI / 180.0), Eigen::Vector3f::UnitZ())
                .toRotationMatrix();
        for (auto& normal : cloud.normals_in_world) {
          normal = world_from_cylinder * polyhedron.face_normals[face];
        }
        std::vector<double> expected(faces);
        double total = 0;
        for (int g = 0; g < faces; ++g) {
          expected[g] =
              std::max(0.0f, polyhedron.face_normals[face].dot(polyhedron.face_normals[g]));
          total += expected[g];
        }
        const std::vector<float> descriptor = Fast(options, cloud, hypothesis_deg);
        int full = 0;
        for (int block = 0; block < options.grid().blocks(); ++block) {
          const float* bins = descriptor.data() + size_t(block) * faces;
          double sum = 0;
          for (int g = 0; g < faces; ++g) sum += bins[g];
          if (sum == 0) continue;
          ++full;
          for (int g = 0; g < faces; ++g) EXPECT_NEAR(bins[g], expected[g] / total, 1e-5);
        }
        EXPECT_GT(full, 0);
      }
    }
  }
}

TEST(Descriptor, HypothesisSetsAzimuthZeroAndTheNormalFrame) {
  // One point 10° past the hypothesised front (world azimuth 100°, facing 90°) at mid height with a
  // world normal +y, and its mirror image through the axis with normal -y.
  const float x = static_cast<float>(0.33 * std::cos(100 * M_PI / 180));
  const float y = static_cast<float>(0.33 * std::sin(100 * M_PI / 180));
  Cloud cloud;
  cloud.points_in_world = {{x, y, 1.1f}, {-x, -y, 1.1f}};
  cloud.normals_in_world = {{0, 1, 0}, {0, -1, 0}};
  DescriptorOptions options;
  options.polyhedron = PolyhedronKind::kCube;  // faces +x -x +y -y +z -z
  const CylinderGrid grid = options.grid();
  const std::vector<float> descriptor = Fast(options, cloud, 90.0);
  // Facing 90°, the first point is in sector 0 and its normal is the cylinder's +x (face 0).
  const int radial = grid.RadialIndex(0.33 * 0.33);
  const int axial = grid.AxialIndex(1.1);
  const int front_block = grid.BlockIndex(radial, 0, axial);
  const int back_block = grid.BlockIndex(radial, grid.AzimuthIndex(M_PI + 0.17), axial);
  EXPECT_FLOAT_EQ(descriptor[front_block * 6 + 0], 1.0f);
  EXPECT_FLOAT_EQ(descriptor[back_block * 6 + 1], 1.0f);
  double total = 0;
  for (float value : descriptor) total += value;
  EXPECT_FLOAT_EQ(total, 2.0f);
}

TEST(Descriptor, PointsOutsideTheCylinderAreIgnoredAndCounted) {
  Cloud cloud;
  cloud.points_in_world = {{0.1f, 0, 0.5f},   {-0.1f, 0, 0.5f},   // inside
                           {0.0f, 0, -0.05f},                     // below the floor
                           {0.0f, 0, 2.05f},                      // above the top
                           {0.8f, 0, 1.0f},   {-0.8f, 0, 1.0f}};  // beyond the radius
  cloud.normals_in_world.assign(cloud.points_in_world.size(), Eigen::Vector3f(0, 0, 1));
  const DescriptorOptions options;
  const CylHon describer(options);
  const PreparedCloud prepared = describer.Prepare(cloud.points_in_world, cloud.normals_in_world);
  EXPECT_EQ(prepared.points_inside, 2);
  EXPECT_EQ(prepared.points_outside, 4);
  EXPECT_EQ(prepared.points_invalid, 0);
  Cloud inside;
  inside.points_in_world.assign(cloud.points_in_world.begin(), cloud.points_in_world.begin() + 2);
  inside.normals_in_world.assign(cloud.normals_in_world.begin(),
                                 cloud.normals_in_world.begin() + 2);
  ExpectNear(describer.Describe(prepared, 0.0), Fast(options, inside, 0.0), 0.0);
}

TEST(Descriptor, FastAtan2MatchesStdAtan2) {
  Rng rng(11);
  std::normal_distribution<double> gauss;
  double worst = 0;
  for (int i = 0; i < 100000; ++i) {
    const double y = gauss(rng), x = gauss(rng);
    worst = std::max(worst, std::abs(FastAtan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 1e-9);
  for (double y : {-1.0, 0.0, 1.0})
    for (double x : {-1.0, 0.0, 1.0})
      EXPECT_NEAR(FastAtan2(y, x), std::atan2(y, x), 1e-12) << y << " " << x;
}

TEST(CylinderGrid, RingsSectorsAndSections) {
  CylinderGrid grid;  // R 0.5, 5 rings, 8 sectors, 8 sections, H 2
  EXPECT_EQ(grid.RadialIndex(0.0), 0);
  EXPECT_EQ(grid.RadialIndex(0.15 * 0.15), 1);
  EXPECT_EQ(grid.RadialIndex(0.25), 4);  // on the outer wall: inside
  EXPECT_EQ(grid.RadialIndex(0.2501), -1);
  grid.equal_area_rings = true;  // boundaries at 0.5 sqrt(k/5)
  EXPECT_EQ(grid.RadialIndex(0.25 * 0.19), 0);
  EXPECT_EQ(grid.RadialIndex(0.25 * 0.21), 1);
  EXPECT_EQ(grid.RadialIndex(0.25 * 0.99), 4);
  EXPECT_EQ(grid.AxialIndex(-0.001), -1);
  EXPECT_EQ(grid.AxialIndex(0.0), 0);
  EXPECT_EQ(grid.AxialIndex(0.26), 1);
  EXPECT_EQ(grid.AxialIndex(2.0), 7);
  EXPECT_EQ(grid.AxialIndex(2.001), -1);
  EXPECT_EQ(grid.AzimuthIndex(0.01), 0);
  EXPECT_EQ(grid.AzimuthIndex(-0.01), 7);
  EXPECT_EQ(grid.AzimuthIndex(M_PI / 4 + 0.01), 1);
  EXPECT_EQ(grid.AzimuthIndex(2 * M_PI + 0.01), 0);
  EXPECT_EQ(grid.BlockIndex(4, 7, 7), 319);
  EXPECT_EQ(grid.BlockIndex(1, 0, 0), 1);  // radial varies fastest
  EXPECT_EQ(grid.BlockIndex(0, 1, 0), 5);
}

}  // namespace
}  // namespace cylhon
