#include "cpc/plane_inliers.h"

#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace cylhon {

PlaneInlierCounter::PlaneInlierCounter(const float* xyz, size_t count, size_t stride_floats)
    : size_(count) {
  const size_t padded = (count + 3) / 4 * 4;
  x_.assign(padded, 0.0f), y_.assign(padded, 0.0f), z_.assign(padded, 0.0f);
  for (size_t i = 0; i < count; ++i) {
    const float* point = xyz + i * stride_floats;
    x_[i] = point[0], y_[i] = point[1], z_[i] = point[2];
  }
}

size_t PlaneInlierCounter::Count(const float* plane, double threshold) const {
  const float a = plane[0], b = plane[1], c = plane[2], d = plane[3];
  // The largest float f with double(f) < threshold.
  float below = static_cast<float>(threshold);
  if (static_cast<double>(below) >= threshold)
    below = std::nextafter(below, -std::numeric_limits<float>::infinity());
  size_t i = 0, count = 0;
#if defined(__SSE2__)
  const __m128 va = _mm_set1_ps(a), vb = _mm_set1_ps(b), vc = _mm_set1_ps(c), vd = _mm_set1_ps(d);
  const __m128 limit = _mm_set1_ps(below), sign = _mm_set1_ps(-0.0f);
  __m128i inliers = _mm_setzero_si128();
  for (; i + 4 <= size_; i += 4) {
    const __m128 ax_cz =
        _mm_add_ps(_mm_mul_ps(va, _mm_loadu_ps(&x_[i])), _mm_mul_ps(vc, _mm_loadu_ps(&z_[i])));
    const __m128 by_d = _mm_add_ps(_mm_mul_ps(vb, _mm_loadu_ps(&y_[i])), vd);
    const __m128 distance = _mm_andnot_ps(sign, _mm_add_ps(ax_cz, by_d));
    // The comparison's all-ones lanes are -1: subtracting them counts.
    inliers = _mm_sub_epi32(inliers, _mm_castps_si128(_mm_cmple_ps(distance, limit)));
  }
  alignas(16) int32_t lanes[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), inliers);
  count = static_cast<size_t>(lanes[0]) + lanes[1] + lanes[2] + lanes[3];
#endif
  for (; i < size_; ++i) {
    const float distance = std::abs((a * x_[i] + c * z_[i]) + (b * y_[i] + d));
    if (distance <= below) ++count;
  }
  return count;
}

}  // namespace cylhon
