// classify/rbf_dots.h: every product is the plain chunked sum (the same bits on every CPU and in
// every batch, which Eigen's product was not: a row alone went through its matrix-vector kernel),
// and it is the product Eigen computed for the former scores to within rounding. Support-vector
// counts around the 8-lane blocks, depths around the 128-value chunks, row counts around the
// 4-row tiles.
#include "classify/rbf_dots.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "core/rng.h"

namespace cylhon {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The former SvmModel code: dots(sv, r), l × count column-major.
Eigen::MatrixXd EigenChunkedDots(const RowMajor& sv, const Eigen::MatrixXd& x) {
  constexpr int kChunk = RbfDotsMatrix::kDepthChunk;
  Eigen::MatrixXd dots = Eigen::MatrixXd::Zero(sv.rows(), x.cols());
  for (int first = 0; first < sv.cols(); first += kChunk) {
    const int depth = std::min<int>(kChunk, static_cast<int>(sv.cols()) - first);
    dots.noalias() += sv.middleCols(first, depth) * x.middleRows(first, depth);
  }
  return dots;
}

// Values like libsvm's 8-digit descriptor entries: a third zero, the rest in (0, 1), a few
// negative.
double Value(Rng& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double u = unit(rng);
  if (u < 0.33) return 0.0;
  return u < 0.4 ? -unit(rng) : unit(rng);
}

// The defined order: per chunk of 128 values, the products added in order from zero, one rounding
// for each multiply and each add; the chunks' sums added in order.
double ChunkedSum(const RowMajor& sv, int s, const std::vector<double>& rows, int r) {
  const int dimension = static_cast<int>(sv.cols());
  double total = 0.0;
  for (int first = 0; first < dimension; first += RbfDotsMatrix::kDepthChunk) {
    double chunk = 0.0;
    for (int d = first; d < std::min(dimension, first + RbfDotsMatrix::kDepthChunk); ++d) {
      volatile double product = sv(s, d) * rows[size_t(r) * dimension + d];  // no fused add
      chunk += product;
    }
    total += chunk;
  }
  return total;
}

TEST(RbfDots, EachProductIsThePlainChunkedSumAndEigensToRounding) {
  Rng rng(20261224);
  for (int l : {1, 7, 8, 9, 23, 679}) {
    for (int dimension : {1, 5, 127, 128, 129, 300, 2560}) {
      if (l * dimension > 200000 && !(l == 679 && dimension == 2560)) continue;
      RowMajor sv(l, dimension);
      RbfDotsMatrix packed(l, dimension);
      for (int s = 0; s < l; ++s)
        for (int d = 0; d < dimension; ++d) packed.Set(s, d, sv(s, d) = Value(rng));
      for (int count : {1, 3, 4, 5, 16, 33}) {
        Eigen::MatrixXd x(dimension, count);  // column r is row r
        std::vector<double> rows(static_cast<size_t>(count) * dimension);
        for (int r = 0; r < count; ++r)
          for (int d = 0; d < dimension; ++d)
            rows[size_t(r) * dimension + d] = x(d, r) = Value(rng);
        const Eigen::MatrixXd eigen = EigenChunkedDots(sv, x);
        std::vector<double> dots(static_cast<size_t>(count) * l, -1.0);
        packed.Dots(rows.data(), count, dots.data());
        int not_plain = 0, far_from_eigen = 0;
        for (int r = 0; r < count; ++r) {
          for (int s = 0; s < l; ++s) {
            const double dot = dots[size_t(r) * l + s];
            const double plain = ChunkedSum(sv, s, rows, r);
            not_plain += std::memcmp(&dot, &plain, sizeof dot) != 0;
            // Two orders of the same sum of non-negative-ish terms: within a few ulps of the sum
            // of the terms' magnitudes.
            const double magnitude = sv.row(s).cwiseAbs().dot(x.col(r).cwiseAbs());
            far_from_eigen += !(std::abs(dot - eigen(s, r)) <= 1e-13 * magnitude);
          }
        }
        EXPECT_EQ(not_plain, 0) << l << " support vectors, " << dimension << " values, " << count
                                << " rows";
        EXPECT_EQ(far_from_eigen, 0)
            << l << " support vectors, " << dimension << " values, " << count << " rows";
      }
    }
  }
}

TEST(RbfDots, ARowGetsTheSameBitsAloneAndInABatch) {
  Rng rng(7);
  const int l = 37, dimension = 300, count = 11;
  RbfDotsMatrix packed(l, dimension);
  for (int s = 0; s < l; ++s)
    for (int d = 0; d < dimension; ++d) packed.Set(s, d, Value(rng));
  std::vector<double> rows(size_t(count) * dimension);
  for (double& value : rows) value = Value(rng);
  std::vector<double> batch(size_t(count) * l);
  packed.Dots(rows.data(), count, batch.data());
  for (int r = 0; r < count; ++r) {
    std::vector<double> alone(l);
    packed.Dots(rows.data() + size_t(r) * dimension, 1, alone.data());
    EXPECT_EQ(std::memcmp(alone.data(), batch.data() + size_t(r) * l, l * sizeof(double)), 0)
        << "row " << r;
  }
}

// With a support vector not finite, inf · 0 is NaN: no depth may be skipped.
TEST(RbfDots, ASupportVectorNotFiniteGivesNaNAsEveryProductWould) {
  RbfDotsMatrix packed(2, 4);
  for (int d = 0; d < 4; ++d) packed.Set(0, d, 0.5), packed.Set(1, d, 0.25);
  packed.Set(1, 2, std::numeric_limits<double>::infinity());
  const std::vector<double> rows = {1, 1, 0, 1};  // the infinite value meets a zero
  std::vector<double> dots(2);
  packed.Dots(rows.data(), 1, dots.data());
  EXPECT_EQ(dots[0], 1.5);
  EXPECT_TRUE(std::isnan(dots[1]));
}

TEST(RbfDots, NoRowsOrNoSupportVectorsGiveNothingToRead) {
  RbfDotsMatrix empty(0, 10);
  std::vector<double> row(10, 1.0);
  empty.Dots(row.data(), 1, nullptr);  // l = 0: nothing written
  RbfDotsMatrix one(1, 10);
  one.Dots(row.data(), 0, nullptr);  // count = 0: nothing written
  EXPECT_EQ(one.rows(), 1);
  EXPECT_EQ(one.dimension(), 10);
}

}  // namespace
}  // namespace cylhon
