// The random draws of the Kinect model (kinect_renderer.h), 16 pixels at a time.
//
// Counter-based: every draw is a function of (seed, pixel, channel) alone, so a view does not
// depend on the order its pixels are visited in, and any pixel can be regenerated alone:
//   uniform   u = (Mix(seed ^ Mix(8·pixel + channel)) >> 11 + 0.5) / 2^53, in (0, 1), with Mix
//             SplitMix64's finaliser;
//   Gaussian  Box–Muller from the float uniforms u1 (channel) and u2 (channel + 4):
//             r = sqrt(-2 ln u1), a = 6.2831853·u2, the pair (r cos a, r sin a).
// ln, sin and cos are this file's own, computed in double and rounded once to float, so the draws
// are the same bits on every CPU and every clone (glibc's logf and sincosf pick an FMA variant at
// run time). They are the correctly rounded float values but where the double result lies within
// about 1e-15 of a rounding boundary.
#pragma once

#include <cstdint>

namespace cylhon {

/// \brief How many pixels one call draws for.
constexpr int kNoiseLanes = 16;

/// \brief The uniform draw of (seed, pixel, channel), in (0, 1).
double NoiseUniform(uint64_t seed, uint64_t pixel, uint64_t channel);

/// \brief NoiseUniform for kNoiseLanes pixels.
void NoiseUniforms(uint64_t seed, const int32_t pixel[kNoiseLanes], uint64_t channel,
                   double uniform[kNoiseLanes]);

/// \brief Box–Muller pairs for kNoiseLanes pixels: r cos a into `first`, and r sin a into
/// `second` unless it is null. Pixels are any int32 (a lane's value does not matter to the others).
void NoiseGaussians(uint64_t seed, const int32_t pixel[kNoiseLanes], uint64_t channel,
                    float first[kNoiseLanes], float* second);

}  // namespace cylhon
