// Built with -ffp-contract=off (CMakeLists.txt): a multiply and the add after it stay two roundings
// in every clone, as in the SSE2 default one, so the clones give the same bits.
#include "classify/rbf_dots.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.h"

namespace cylhon {
namespace {

// Four doubles in a GCC vector: AVX2's ymm in the avx2 clone, two SSE2 registers in the default
// one. Each lane's arithmetic is the scalar one, so the clones give the same bits.
typedef double Vec4 __attribute__((vector_size(32), aligned(8)));

constexpr int kRowsPerTile = 4;

// dots[r · l + sv] += s_sv · x_r for every row and support vector, chunk by chunk. Within a chunk
// a tile of 4 rows visits only the depths where one of its rows is not zero: with finite support
// vectors a skipped product is ±0, and adding ±0 leaves a sum unchanged (none is ever −0: each
// starts at +0, and +0 + −0 = +0), so the sums are those of every depth. A frame's descriptor rows
// are 8-21 % non-zero (13-38 % for a tile of one candidate's 4 hypotheses). `skip_zeros` false
// (a support vector not finite) visits every depth.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void DotsKernel(const double* packed, int l, int dimension, const double* x, int count,
                bool skip_zeros, double* dots) {
  constexpr int kLanes = RbfDotsMatrix::kLanes;
  constexpr int kChunk = RbfDotsMatrix::kDepthChunk;
  const int blocks = (l + kLanes - 1) / kLanes;
  const int tiles = (count + kRowsPerTile - 1) / kRowsPerTile;
  // Per tile, the chunk's depths it visits (ascending) and how many. A block's chunk of support
  // vectors (8 KB) is read once from memory for all the tiles, then from the L1 cache.
  std::vector<int> depths(static_cast<size_t>(tiles) * kChunk);
  std::vector<int> visited(tiles);
  std::vector<const double*> rows(static_cast<size_t>(tiles) * kRowsPerTile);
  for (int first = 0; first < dimension; first += kChunk) {
    const int depth = std::min(kChunk, dimension - first);
    for (int tile = 0; tile < tiles; ++tile) {
      // Rows past `count` repeat the last row and are not stored.
      const double** row = rows.data() + static_cast<size_t>(tile) * kRowsPerTile;
      for (int j = 0; j < kRowsPerTile; ++j) {
        const int r = std::min(tile * kRowsPerTile + j, count - 1);
        row[j] = x + static_cast<size_t>(r) * dimension + first;
      }
      int* visit = depths.data() + static_cast<size_t>(tile) * kChunk;
      int n = 0;
      for (int k = 0; k < depth; ++k) {
        if (!skip_zeros || row[0][k] != 0 || row[1][k] != 0 || row[2][k] != 0 || row[3][k] != 0)
          visit[n++] = k;
      }
      visited[tile] = n;
    }
    for (int block = 0; block < blocks; ++block) {
      const double* s = packed + (static_cast<size_t>(block) * dimension + first) * kLanes;
      for (int tile = 0; tile < tiles; ++tile) {
        const int r0 = tile * kRowsPerTile;
        const double* const* row = rows.data() + static_cast<size_t>(tile) * kRowsPerTile;
        const int* visit = depths.data() + static_cast<size_t>(tile) * kChunk;
        // Eight accumulators, named so that they stay in registers: rows 0-3 × lanes 0-3 / 4-7.
        Vec4 low0 = {}, high0 = {}, low1 = {}, high1 = {}, low2 = {}, high2 = {}, low3 = {},
             high3 = {};
        for (int i = 0; i < visited[tile]; ++i) {
          const int k = visit[i];
          Vec4 s_low, s_high;
          std::memcpy(&s_low, s + static_cast<size_t>(k) * kLanes, sizeof s_low);
          std::memcpy(&s_high, s + static_cast<size_t>(k) * kLanes + 4, sizeof s_high);
          // vector × scalar: the scalar in every lane
          const double x0 = row[0][k], x1 = row[1][k], x2 = row[2][k], x3 = row[3][k];
          low0 = low0 + s_low * x0;
          high0 = high0 + s_high * x0;
          low1 = low1 + s_low * x1;
          high1 = high1 + s_high * x1;
          low2 = low2 + s_low * x2;
          high2 = high2 + s_high * x2;
          low3 = low3 + s_low * x3;
          high3 = high3 + s_high * x3;
        }
        const Vec4 low[kRowsPerTile] = {low0, low1, low2, low3};
        const Vec4 high[kRowsPerTile] = {high0, high1, high2, high3};
        const int lanes = std::min(kLanes, l - block * kLanes);
        for (int j = 0; j < kRowsPerTile && r0 + j < count; ++j) {
          double* out =
              dots + static_cast<size_t>(r0 + j) * l + static_cast<size_t>(block) * kLanes;
          double sums[kLanes];
          std::memcpy(sums, &low[j], sizeof low[j]);
          std::memcpy(sums + 4, &high[j], sizeof high[j]);
          for (int lane = 0; lane < lanes; ++lane) out[lane] += sums[lane];
        }
      }
    }
  }
}

}  // namespace

RbfDotsMatrix::RbfDotsMatrix(int l, int dimension)
    : l_(l),
      dimension_(dimension),
      packed_(static_cast<size_t>((l + kLanes - 1) / kLanes) * dimension * kLanes, 0.0) {
  CYLHON_CHECK(l >= 0 && dimension >= 0);
}

void RbfDotsMatrix::Set(int sv, int d, double value) {
  CYLHON_CHECK(sv >= 0 && sv < l_ && d >= 0 && d < dimension_);
  packed_[(static_cast<size_t>(sv / kLanes) * dimension_ + d) * kLanes + sv % kLanes] = value;
  if (!std::isfinite(value)) finite_ = false;
}

void RbfDotsMatrix::Dots(const double* x, int count, double* dots) const {
  if (count == 0 || l_ == 0) return;
  std::fill(dots, dots + static_cast<size_t>(count) * l_, 0.0);
  if (dimension_ == 0) return;
  DotsKernel(packed_.data(), l_, dimension_, x, count, finite_, dots);
}

}  // namespace cylhon
