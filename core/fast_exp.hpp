// exp() for the pair loops, inlined so that a loop over neighbours vectorises
// (a call into libm makes the compiler spill the vector registers around it).
// Always inlined: a unit of a few hundred loop instantiations exhausts GCC's
// inlining budget, and one call left in a loop keeps it scalar (measured: the
// droplet's force loop 4.4x slower when a change elsewhere tipped it).
// Range reduction x = n ln2 + r with |r| <= ln2/2 (Cody & Waite 1980, "Software
// Manual for the Elementary Functions"), then a Taylor polynomial for exp(r):
// degree 13 in double (truncation < 1e-17 relative) and degree 7 in float
// (< 2e-8). The result is scaled by 2^n through the exponent bits. Arguments
// below -700 (-87 in float) are clamped there, so masked-out lanes with huge
// distances stay finite; the pair loops only need exp of non-positive numbers.
#pragma once

#include <bit>
#include <cstdint>

namespace dca::core {

[[gnu::always_inline]] inline double fast_exp(double x) {
  x = x < -700.0 ? -700.0 : x;
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 split (fdlibm)
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52: rounds to an integer
  const double t = x * kLog2e + kShift;
  const double n = t - kShift;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // t's low mantissa bits hold n; adding n to the exponent field multiplies by 2^n.
  const std::int64_t k = std::bit_cast<std::int64_t>(t) - std::bit_cast<std::int64_t>(kShift);
  return std::bit_cast<double>(std::bit_cast<std::int64_t>(p) + (k << 52));
}

[[gnu::always_inline]] inline float fast_exp(float x) {
  x = x < -87.0f ? -87.0f : x;
  constexpr float kLog2e = 1.44269504f;
  constexpr float kLn2Hi = 0.693359375f;  // ln 2 split (Cephes)
  constexpr float kLn2Lo = -2.12194440e-4f;
  constexpr float kShift = 12582912.0f;  // 1.5 * 2^23
  const float t = x * kLog2e + kShift;
  const float n = t - kShift;
  const float r = (x - n * kLn2Hi) - n * kLn2Lo;
  float p = 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const std::int32_t k = std::bit_cast<std::int32_t>(t) - std::bit_cast<std::int32_t>(kShift);
  return std::bit_cast<float>(std::bit_cast<std::int32_t>(p) + (k << 23));
}

}  // namespace dca::core
