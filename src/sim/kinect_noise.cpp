#include "sim/kinect_noise.h"

#include <cstring>

// Built with -ffp-contract=off (CMakeLists.txt): every clone rounds each multiply and each add,
// so every clone gives the same bits.
// The vector types are passed and returned only between inlined functions: GCC's ABI note does
// not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace cylhon {
namespace {

// Eight lanes of each type (GCC splits them where the clone's registers are narrower).
using U64x8 = uint64_t __attribute__((vector_size(64)));
using I64x8 = int64_t __attribute__((vector_size(64)));
using F64x8 = double __attribute__((vector_size(64)));
using F32x8 = float __attribute__((vector_size(32)));
using U32x8 = uint32_t __attribute__((vector_size(32)));
using I32x8 = int32_t __attribute__((vector_size(32)));
constexpr int kWidth = 8;

// SplitMix64's finaliser.
template <typename T>
inline __attribute__((always_inline)) T Mix(const T& value) {
  T x = value;
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The exact double of v < 2^53 (x86-64 before AVX-512 has no unsigned 64-bit conversion).
inline __attribute__((always_inline)) F64x8 ToDouble(const U64x8& v) {
  const U64x8 low = (v & 0xffffffffULL) | 0x4330000000000000ULL;  // 2^52 + low
  const U64x8 high = (v >> 32) | 0x4530000000000000ULL;           // 2^84 + high·2^32
  return (reinterpret_cast<F64x8>(high) - 0x1p84) + (reinterpret_cast<F64x8>(low) - 0x1p52);
}

inline __attribute__((always_inline)) F64x8 Uniforms(uint64_t seed, const U64x8& pixel,
                                                     uint64_t channel) {
  const U64x8 bits = Mix(seed ^ Mix(pixel * 8 + channel));
  return (ToDouble(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

// ln x for positive normal floats: x = m·2^e with m in [√½, √2), ln m = 2 atanh s with
// s = (m − 1)/(m + 1), |s| < 0.172, by its series to s^15 (the next term is below 1e-13 of the
// sum).
inline __attribute__((always_inline)) F32x8 Log(const F32x8& x) {
  const U32x8 bits = reinterpret_cast<U32x8>(x);
  const I32x8 e = reinterpret_cast<I32x8>(bits - 0x3f3504f3u) >> 23;
  const U32x8 m_bits = bits - (reinterpret_cast<U32x8>(e) << 23);
  const F64x8 m = __builtin_convertvector(reinterpret_cast<F32x8>(m_bits), F64x8);
  const F64x8 s = (m - 1) / (m + 1);
  const F64x8 s2 = s * s;
  const F64x8 series =
      s2 * (1.0 / 3 +
            s2 * (1.0 / 5 +
                  s2 * (1.0 / 7 +
                        s2 * (1.0 / 9 + s2 * (1.0 / 11 + s2 * (1.0 / 13 + s2 * (1.0 / 15)))))));
  const F64x8 ln_m = 2 * s + 2 * s * series;
  return __builtin_convertvector(__builtin_convertvector(e, F64x8) * 0.69314718055994530942 + ln_m,
                                 F32x8);
}

// sin a and cos a for 0 ≤ a < 2^20: a = k·π/2 + r, |r| ≤ π/4 (Cody–Waite: k·π/2's first part is
// exact), Taylor series of sin r to r^15 and cos r to r^16, then the quadrant k mod 4.
inline __attribute__((always_inline)) void SinCos(const F32x8& a, F32x8* sine, F32x8* cosine) {
  const F64x8 x = __builtin_convertvector(a, F64x8);
  constexpr double kRound = 0x1.8p52;  // adding it rounds to an integer, kept in the low bits
  const F64x8 shifted = x * 0.63661977236758134308 + kRound;
  const F64x8 k = shifted - kRound;
  const U64x8 quadrant = reinterpret_cast<U64x8>(shifted);
  const F64x8 r = (x - k * 1.57079632673412561417) - k * 6.07710050650619224932e-11;
  const F64x8 r2 = r * r;
  const F64x8 sin_r =
      r + r * r2 *
              (-1.0 / 6 +
               r2 * (1.0 / 120 +
                     r2 * (-1.0 / 5040 +
                           r2 * (1.0 / 362880 +
                                 r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800.0 +
                                                               r2 * (-1.0 / 1307674368000.0)))))));
  const F64x8 cos_r =
      1 + r2 * (-0.5 +
                r2 * (1.0 / 24 + r2 * (-1.0 / 720 +
                                       r2 * (1.0 / 40320 +
                                             r2 * (-1.0 / 3628800 +
                                                   r2 * (1.0 / 479001600 +
                                                         r2 * (-1.0 / 87178291200.0 +
                                                               r2 * (1.0 / 20922789888000.0))))))));
  // Quadrant k: (sin, cos) = (S, C), (C, −S), (−S, −C), (−C, S).
  const I64x8 odd = reinterpret_cast<I64x8>((quadrant & 1) != 0);
  const F64x8 sin_abs = odd ? cos_r : sin_r;
  const F64x8 cos_abs = odd ? sin_r : cos_r;
  const U64x8 sin_sign = (quadrant & 2) << 62;
  const U64x8 cos_sign = ((quadrant + 1) & 2) << 62;
  const U64x8 sin_bits = reinterpret_cast<U64x8>(sin_abs) ^ sin_sign;
  const U64x8 cos_bits = reinterpret_cast<U64x8>(cos_abs) ^ cos_sign;
  *sine = __builtin_convertvector(reinterpret_cast<F64x8>(sin_bits), F32x8);
  *cosine = __builtin_convertvector(reinterpret_cast<F64x8>(cos_bits), F32x8);
}

inline __attribute__((always_inline)) U64x8 Lanes(const int32_t* pixel) {
  U64x8 lanes;
  for (int i = 0; i < kWidth; ++i) lanes[i] = static_cast<uint64_t>(static_cast<int64_t>(pixel[i]));
  return lanes;
}

}  // namespace

double NoiseUniform(uint64_t seed, uint64_t pixel, uint64_t channel) {
  const uint64_t bits = Mix(seed ^ Mix(pixel * 8 + channel));
  return (static_cast<double>(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void NoiseUniforms(
    uint64_t seed, const int32_t pixel[kNoiseLanes], uint64_t channel,
    double uniform[kNoiseLanes]) {
  for (int g = 0; g < kNoiseLanes; g += kWidth) {
    const F64x8 u = Uniforms(seed, Lanes(pixel + g), channel);
    std::memcpy(uniform + g, &u, sizeof(u));
  }
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void NoiseGaussians(
    uint64_t seed, const int32_t pixel[kNoiseLanes], uint64_t channel, float first[kNoiseLanes],
    float* second) {
  for (int g = 0; g < kNoiseLanes; g += kWidth) {
    const U64x8 lanes = Lanes(pixel + g);
    const F32x8 u1 = __builtin_convertvector(Uniforms(seed, lanes, channel), F32x8);
    const F32x8 u2 = __builtin_convertvector(Uniforms(seed, lanes, channel + 4), F32x8);
    const F32x8 minus_two_ln = -2.0f * Log(u1);
    F32x8 radius;
    for (int i = 0; i < kWidth; ++i) radius[i] = __builtin_sqrtf(minus_two_ln[i]);
    F32x8 sine, cosine;
    SinCos(6.2831853f * u2, &sine, &cosine);
    const F32x8 x = radius * cosine;
    std::memcpy(first + g, &x, sizeof(x));
    if (second != nullptr) {
      const F32x8 y = radius * sine;
      std::memcpy(second + g, &y, sizeof(y));
    }
  }
}

}  // namespace cylhon
