// The support vector · row products of an RBF model's dense scoring (SvmModel::Scores), as a packed
// matrix and one kernel: every product summed in the same order, with the same roundings, on every
// CPU, so the scores are the same bytes wherever they are computed.
//
//   RbfDotsMatrix matrix(l, dimension);           // then matrix.Set(sv, d, value) for each entry
//   matrix.Dots(x, count, dots);                  // dots[r * l + sv] = s_sv · x_r
#pragma once

#include <cstddef>
#include <vector>

namespace cylhon {

/// \brief `l` support vectors of `dimension` values, packed for RbfDotsMatrix::Dots.
class RbfDotsMatrix {
 public:
  RbfDotsMatrix() = default;
  RbfDotsMatrix(int l, int dimension);

  int rows() const { return l_; }
  int dimension() const { return dimension_; }
  void Set(int sv, int d, double value);

  /// \brief dots[r · l + sv] = Σ_d s_sv[d] · x[r · dimension + d] for r < count. The sum over d
  /// runs in chunks of kDepthChunk values: each chunk's products are added in order from zero,
  /// without fused multiply-adds, and the chunks' sums are added in order, so a row's dots have
  /// the same bits on every CPU and in any batch. One pass over the packed matrix with no packing
  /// per call, in vectors of 8 support vectors (AVX2 where the CPU has it, the same sums in SSE2
  /// otherwise), skipping the depths where a tile of 4 rows is all zeros (exact: the sums do not
  /// change). Within 1e-13 of the Eigen product it replaced, which summed a row alone (its
  /// matrix-vector kernel) and the last few support vectors in other orders.
  void Dots(const double* x, int count, double* dots) const;

  static constexpr int kDepthChunk = 128;
  static constexpr int kLanes = 8;  // support vectors per packed block

 private:
  int l_ = 0;
  int dimension_ = 0;
  std::vector<double> packed_;  // [block][d][lane]: support vector block · kLanes + lane
  bool finite_ = true;          // every value finite: products with a zero of x may be skipped
};

}  // namespace cylhon
