// The Kinect model's random draws: counter-based (a lane's draw is its pixel's alone), standard
// normal, and the float rounding of Box–Muller computed with double-precision libm.
#include "sim/kinect_noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

namespace cylhon {
namespace {

uint32_t Bits(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  return bits;
}

// Box–Muller as kinect_noise.h defines it, with ln, sin and cos in double, each rounded to float.
void ReferencePair(uint64_t seed, int32_t pixel, uint64_t channel, float* first, float* second) {
  const float u1 =
      static_cast<float>(NoiseUniform(seed, static_cast<uint64_t>(int64_t{pixel}), channel));
  const float u2 =
      static_cast<float>(NoiseUniform(seed, static_cast<uint64_t>(int64_t{pixel}), channel + 4));
  const float radius = std::sqrt(-2.0f * static_cast<float>(std::log(static_cast<double>(u1))));
  const float angle = 6.2831853f * u2;
  *first = radius * static_cast<float>(std::cos(static_cast<double>(angle)));
  *second = radius * static_cast<float>(std::sin(static_cast<double>(angle)));
}

TEST(KinectNoise, UniformsAreTheScalarDrawOfEachLane) {
  int32_t pixels[kNoiseLanes];
  double uniforms[kNoiseLanes];
  for (uint64_t seed : {0ULL, 7ULL, 0xfedcba9876543210ULL}) {
    for (int32_t first : {-1000, 0, 307183, 2147483631}) {
      std::iota(pixels, pixels + kNoiseLanes, first);
      NoiseUniforms(seed, pixels, 2, uniforms);
      for (int lane = 0; lane < kNoiseLanes; ++lane) {
        const double expected = NoiseUniform(seed, static_cast<uint64_t>(int64_t{pixels[lane]}), 2);
        EXPECT_EQ(uniforms[lane], expected) << "pixel " << pixels[lane];
        EXPECT_GT(uniforms[lane], 0.0);
        EXPECT_LT(uniforms[lane], 1.0);
      }
    }
  }
}

TEST(KinectNoise, GaussiansAreDoublePrecisionBoxMullerRoundedToFloat) {
  int32_t pixels[kNoiseLanes];
  float first[kNoiseLanes], second[kNoiseLanes];
  int64_t values = 0, exact = 0;
  for (uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    for (int32_t base = -64; base < 120000; base += kNoiseLanes) {
      std::iota(pixels, pixels + kNoiseLanes, base);
      NoiseGaussians(seed, pixels, 0, first, second);
      for (int lane = 0; lane < kNoiseLanes; ++lane) {
        float expected_first, expected_second;
        ReferencePair(seed, pixels[lane], 0, &expected_first, &expected_second);
        for (const auto& [got, expected] :
             {std::pair{first[lane], expected_first}, std::pair{second[lane], expected_second}}) {
          ++values;
          if (Bits(got) == Bits(expected)) {
            ++exact;
          } else {
            // Where the two roundings differ, by one float step of the product's factors.
            ASSERT_NEAR(got, expected, 4e-7f * std::max(1.0f, std::abs(expected)))
                << "seed " << seed << " pixel " << pixels[lane];
          }
        }
      }
    }
  }
  EXPECT_GE(static_cast<double>(exact), 0.99999 * static_cast<double>(values))
      << exact << " of " << values << " bit-equal";
}

TEST(KinectNoise, ALanesDrawDependsOnItsPixelOnly) {
  int32_t pixels[kNoiseLanes], shuffled[kNoiseLanes];
  float first[kNoiseLanes], second[kNoiseLanes], shuffled_first[kNoiseLanes], alone[kNoiseLanes];
  std::iota(pixels, pixels + kNoiseLanes, 5000);
  for (int lane = 0; lane < kNoiseLanes; ++lane)
    shuffled[lane] = pixels[(lane * 7 + 3) % kNoiseLanes];
  NoiseGaussians(11, pixels, 1, first, second);
  NoiseGaussians(11, shuffled, 1, shuffled_first, nullptr);
  for (int lane = 0; lane < kNoiseLanes; ++lane) {
    EXPECT_EQ(Bits(shuffled_first[lane]), Bits(first[(lane * 7 + 3) % kNoiseLanes]));
  }
  // The same pixel in every lane, and another seed or channel gives other draws.
  int32_t same[kNoiseLanes];
  std::fill(same, same + kNoiseLanes, pixels[4]);
  NoiseGaussians(11, same, 1, alone, nullptr);
  for (int lane = 0; lane < kNoiseLanes; ++lane) EXPECT_EQ(Bits(alone[lane]), Bits(first[4]));
  NoiseGaussians(12, pixels, 1, alone, nullptr);
  EXPECT_NE(Bits(alone[0]), Bits(first[0]));
  NoiseGaussians(11, pixels, 2, alone, nullptr);
  EXPECT_NE(Bits(alone[0]), Bits(first[0]));
}

TEST(KinectNoise, GaussiansAreStandardNormalAndThePairIsUncorrelated) {
  int32_t pixels[kNoiseLanes];
  float first[kNoiseLanes], second[kNoiseLanes];
  double sum = 0, sum_sq = 0, sum_cross = 0, sum_fourth = 0;
  int64_t n = 0, beyond_two = 0;
  for (int32_t base = 0; base < 200000; base += kNoiseLanes) {
    std::iota(pixels, pixels + kNoiseLanes, base);
    NoiseGaussians(99, pixels, 1, first, second);
    for (int lane = 0; lane < kNoiseLanes; ++lane) {
      for (const double x : {double{first[lane]}, double{second[lane]}}) {
        sum += x;
        sum_sq += x * x;
        sum_fourth += x * x * x * x;
        beyond_two += std::abs(x) > 2;
        ++n;
      }
      sum_cross += double{first[lane]} * second[lane];
    }
  }
  // Five standard errors: mean 1/√n, variance √(2/n), fourth moment √(96/n), cross term 1/√(n/2).
  const double root_n = std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(sum / n, 0.0, 5 / root_n);
  EXPECT_NEAR(sum_sq / n, 1.0, 5 * std::sqrt(2.0) / root_n);
  EXPECT_NEAR(sum_fourth / n, 3.0, 5 * std::sqrt(96.0) / root_n);
  EXPECT_NEAR(sum_cross / (n / 2), 0.0, 5 * std::sqrt(2.0) / root_n);
  // P(|x| > 2) = 0.0455 for a standard normal; binomial standard error.
  EXPECT_NEAR(static_cast<double>(beyond_two) / n, 0.0455, 5 * std::sqrt(0.0455 * 0.9545) / root_n);
}

}  // namespace
}  // namespace cylhon
