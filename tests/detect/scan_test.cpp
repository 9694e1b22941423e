// The dense scan's parts (detect/scan.h): the floor grid's binning, non-maximum suppression, and
// the scan's independence from the order of the points.
#include "detect/scan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

namespace cylhon {
namespace {

std::vector<Eigen::Vector3f> RandomPoints(size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(-2.3f, 1.7f), y(-0.9f, 3.1f), z(0.0f, 2.0f);
  std::vector<Eigen::Vector3f> points;
  for (size_t i = 0; i < count; ++i) points.emplace_back(x(rng), y(rng), z(rng));
  return points;
}

TEST(FloorGrid, EveryFinitePointIsInExactlyTheCellThatContainsIt) {
  std::vector<Eigen::Vector3f> points = RandomPoints(3000, 7);
  points.emplace_back(NAN, 0.0f, 1.0f);  // not binned
  const FloorGrid grid(points, 0.1, 0.3);
  std::vector<int> times_binned(points.size(), 0);
  for (int column = 0; column < grid.columns(); ++column) {
    for (int row = 0; row < grid.rows(); ++row) {
      const Eigen::Vector2d centre = grid.CellCentre(column, row);
      const std::vector<int> inside = grid.CellPoints(column, row);
      EXPECT_EQ(static_cast<int>(inside.size()), grid.CellCount(column, row));
      for (int i : inside) {
        ++times_binned[i];
        EXPECT_LE(std::abs(points[i].x() - centre.x()), 0.05 + 1e-6);
        EXPECT_LE(std::abs(points[i].y() - centre.y()), 0.05 + 1e-6);
      }
      EXPECT_TRUE(std::is_sorted(inside.begin(), inside.end()));  // input order within a cell
    }
  }
  for (size_t i = 0; i + 1 < points.size(); ++i) EXPECT_EQ(times_binned[i], 1) << i;
  EXPECT_EQ(times_binned.back(), 0);
  // The margin: 0.3 m beyond the extent on each side is 3 more cells each way.
  EXPECT_GE(grid.CellCentre(0, 0).x(), -2.3 - 0.3 - 0.1);
  EXPECT_LE(grid.CellCentre(0, 0).x(), -2.3 - 0.3 + 0.1);
}

TEST(FloorGrid, PointsWithinEqualsBruteForceAndCountNearBoundsIt) {
  const std::vector<Eigen::Vector3f> points = RandomPoints(4000, 11);
  const FloorGrid grid(points, 0.1, 0.5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-3.0, 2.5), y(-1.5, 3.8);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d centre(x(rng), y(rng));
    const double radius_m = 0.5;
    std::vector<int> found;
    grid.PointsWithin(centre, radius_m, &found);
    std::set<int> expected;
    for (size_t i = 0; i < points.size(); ++i) {
      if ((points[i].head<2>().cast<double>() - centre).norm() <= radius_m) expected.insert(int(i));
    }
    EXPECT_EQ(std::set<int>(found.begin(), found.end()), expected) << centre.transpose();
    EXPECT_EQ(found.size(), expected.size());  // no point twice
    EXPECT_GE(grid.CountNear(centre, radius_m), static_cast<int>(expected.size()));
  }
}

TEST(FloorGrid, NoFinitePointGivesAnEmptyGrid) {
  const FloorGrid grid({Eigen::Vector3f(NAN, NAN, NAN)}, 0.1);
  EXPECT_EQ(grid.cells(), 0u);
  std::vector<int> found;
  grid.PointsWithin(Eigen::Vector2d::Zero(), 1.0, &found);
  EXPECT_TRUE(found.empty());
  EXPECT_EQ(grid.CountNear(Eigen::Vector2d::Zero(), 1.0), 0);
}

Detection Cell(double x, double y, double score) {
  Detection cell;
  cell.x_m = x;
  cell.y_m = y;
  cell.score = score;
  return cell;
}

// Two bumps of score on a 0.1 m grid, peaks at (0, 0) and (gap, 0).
std::vector<Detection> TwoPeaks(double gap_m) {
  std::vector<Detection> cells;
  for (int i = -10; i <= 30; ++i) {
    for (int j = -10; j <= 10; ++j) {
      const double x = 0.1 * i, y = 0.1 * j;
      const double d1 = std::hypot(x, y), d2 = std::hypot(x - gap_m, y);
      cells.push_back(
          Cell(x, y, std::max(0.9 * std::exp(-d1 * d1 / 0.05), 0.8 * std::exp(-d2 * d2 / 0.05))));
    }
  }
  return cells;
}

TEST(SuppressNonMaxima, TwoPeaksFartherApartThanTheRadiusBothSurvive) {
  const std::vector<Detection> kept = SuppressNonMaxima(TwoPeaks(1.0), 0.4, 0.5);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_NEAR(kept[0].x_m, 0.0, 1e-9);
  EXPECT_NEAR(kept[0].score, 0.9, 1e-9);
  EXPECT_NEAR(kept[1].x_m, 1.0, 1e-9);
  EXPECT_NEAR(kept[1].score, 0.8, 1e-9);
  // Closer than the radius: the weaker peak is suppressed.
  EXPECT_EQ(SuppressNonMaxima(TwoPeaks(0.2), 0.4, 0.5).size(), 1u);
}

TEST(SuppressNonMaxima, APlateauGivesOneDetection) {
  std::vector<Detection> cells;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cells.push_back(Cell(1.0 + 0.1 * i, 2.0 + 0.1 * j, 0.75));
  }
  cells.push_back(Cell(1.1, 2.3, 0.6));  // within the radius of the plateau
  const std::vector<Detection> kept = SuppressNonMaxima(cells, 0.4, 0.5);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_DOUBLE_EQ(kept[0].x_m, 1.0);  // ties go to the smallest x, then y
  EXPECT_DOUBLE_EQ(kept[0].y_m, 2.0);
}

TEST(SuppressNonMaxima, BelowMinScoreNothingAndTheInputOrderDoesNotMatter) {
  EXPECT_TRUE(SuppressNonMaxima(TwoPeaks(1.0), 0.4, 0.95).empty());
  std::vector<Detection> cells = TwoPeaks(0.7);
  const std::vector<Detection> reference = SuppressNonMaxima(cells, 0.4, 0.2);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(cells.begin(), cells.end(), rng);
    const std::vector<Detection> kept = SuppressNonMaxima(cells, 0.4, 0.2);
    ASSERT_EQ(kept.size(), reference.size());
    for (size_t i = 0; i < kept.size(); ++i) {
      EXPECT_EQ(kept[i].x_m, reference[i].x_m);
      EXPECT_EQ(kept[i].y_m, reference[i].y_m);
    }
  }
}

// A vertical shell of radius 0.25 m (a crude person) at centre_xy, normals pointing out.
void AddShell(const Eigen::Vector2d& centre_xy, std::vector<Eigen::Vector3f>* points,
              std::vector<Eigen::Vector3f>* normals) {
  for (int a = 0; a < 60; ++a) {
    const double angle = 2 * M_PI * a / 60;
    for (int h = 0; h < 40; ++h) {
      const Eigen::Vector3f normal(std::cos(angle), std::sin(angle), 0);
      points->push_back(Eigen::Vector3f(centre_xy.x(), centre_xy.y(), 0.04f * h + 0.02f) +
                        0.25f * normal);
      normals->push_back(normal);
    }
  }
}

// A scorer of the row alone: the weight of ring 2 of 5, [0.2, 0.3) m (a cylinder centred on the
// shell sees all of it there; off-centre by a cell or more, part of it falls in other rings).
double InnerMass(const float* row, int dimension, const DescriptorOptions& options) {
  const int faces = options.faces();
  double inner = 0, total = 0;
  for (int i = 0; i < dimension; ++i) {
    const int block = i / faces;
    const int radial = block % options.radial_cuts;
    total += row[i];
    if (radial == 2) inner += row[i];
  }
  return total > 0 ? inner / total : 0;
}

TEST(ScanCloud, FindsEachShellAndDoesNotDependOnThePointOrder) {
  std::vector<Eigen::Vector3f> points, normals;
  AddShell(Eigen::Vector2d(0.05, 0.05), &points, &normals);
  AddShell(Eigen::Vector2d(1.25, 0.45), &points, &normals);
  const DescriptorOptions descriptor;
  ScanOptions scan;
  scan.min_score = 0.9;
  const CylinderScorer scorer = [&](const float* row, int dimension) {
    return InnerMass(row, dimension, descriptor);
  };
  ScanStats stats;
  const std::vector<Detection> found = ScanCloud(points, normals, descriptor, scan, scorer, &stats);
  ASSERT_EQ(found.size(), 2u);
  for (const Detection& detection : found) {
    const bool first = detection.x_m < 0.6;
    EXPECT_NEAR(detection.x_m, first ? 0.05 : 1.25, 1e-6);
    EXPECT_NEAR(detection.y_m, first ? 0.05 : 0.45, 1e-6);
    EXPECT_EQ(detection.points, 2400);
  }
  // Not cells × points: a scored cell gathers only the points near it.
  EXPECT_GT(stats.scored_cells, 0u);
  EXPECT_LT(stats.points_gathered, stats.scored_cells * points.size());

  const std::vector<Detection> all = ScoreFloorGrid(points, normals, descriptor, scan, scorer);
  std::vector<size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(9));
  std::vector<Eigen::Vector3f> shuffled_points, shuffled_normals;
  for (size_t i : order) {
    shuffled_points.push_back(points[i]);
    shuffled_normals.push_back(normals[i]);
  }
  const std::vector<Detection> again =
      ScoreFloorGrid(shuffled_points, shuffled_normals, descriptor, scan, scorer);
  ASSERT_EQ(again.size(), all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(again[i].x_m, all[i].x_m);
    EXPECT_EQ(again[i].y_m, all[i].y_m);
    EXPECT_EQ(again[i].score, all[i].score);  // bit for bit
    EXPECT_EQ(again[i].facing_deg, all[i].facing_deg);
  }
}

TEST(ScanOptions, CheckNamesTheKey) {
  ScanOptions options;
  EXPECT_EQ(options.Check(), "");
  options.grid_step_m = 0;
  EXPECT_NE(options.Check().find("grid_step_m"), std::string::npos);
  options = ScanOptions();
  options.min_points = 0;
  EXPECT_NE(options.Check().find("min_points"), std::string::npos);
}

}  // namespace
}  // namespace cylhon

namespace cylhon {
namespace {

TEST(FirstPassScorer, TheFullScorerSeesOnlyTheRowsTheCheapOnePasses) {
  // cheap = the row's first value, full = its second: rows below 0.1 by the cheap scorer score -inf
  // and never reach the full one.
  std::atomic<size_t> full_calls{0};
  int cheap_calls = 0;
  const CylinderScorer scorer = FirstPassScorer(
      [&cheap_calls](const float* row, int) {
        ++cheap_calls;
        return double(row[0]);
      },
      0.1, [](const float* row, int) { return double(row[1]); }, &full_calls);
  const float passes[2] = {0.3f, 0.9f}, at_bound[2] = {0.1f, 0.2f}, fails[2] = {0.05f, 0.99f};
  EXPECT_DOUBLE_EQ(scorer(passes, 2), double(0.9f));
  EXPECT_DOUBLE_EQ(scorer(at_bound, 2), double(0.2f));
  EXPECT_EQ(scorer(fails, 2), -INFINITY);
  EXPECT_EQ(cheap_calls, 3);
  EXPECT_EQ(full_calls.load(), 2u);
  // A rejected cell is no detection whatever min_score.
  EXPECT_TRUE(SuppressNonMaxima({{0, 0, scorer(fails, 2), 0, 100}}, 0.4, -1e9).empty());
}

}  // namespace
}  // namespace cylhon
