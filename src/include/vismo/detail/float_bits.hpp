// Tests of a value's bits for what floating-point compares would raise on.
// A host simulation may run with FE_INVALID and FE_OVERFLOW trapping
// (gfortran -ffpe-trap=invalid,zero,overflow): an ordered compare with a NaN,
// inf - inf, or a double beyond float converted to float would end it with
// SIGFPE before vismo could report the bad value. Integer tests raise nothing.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

namespace vismo::detail {

/// Whether `v` is neither NaN nor infinite.
inline bool finite_bits(float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits & 0x7f800000u) != 0x7f800000u;
}

inline bool finite_bits(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits & 0x7ff0000000000000u) != 0x7ff0000000000000u;
}

/// Whether |v| is at most `bound` (>= 0), tested on the bits: NaN and
/// infinity are not (magnitudes of non-negative floats, NaN and infinity
/// above every finite one, order as their bit patterns do).
inline bool within_magnitude_bits(float v, float bound) {
  std::uint32_t bits, bound_bits;
  std::memcpy(&bits, &v, sizeof bits);
  std::memcpy(&bound_bits, &bound, sizeof bound_bits);
  return (bits & 0x7fffffffu) <= bound_bits;
}

/// Whether float arithmetic holds `v`: finite, and no larger in magnitude
/// than float's largest value (so that its conversion cannot overflow).
inline bool holds_in_float(float v) { return finite_bits(v); }

inline bool holds_in_float(double v) {
  constexpr double largest = std::numeric_limits<float>::max();
  std::uint64_t bits, largest_bits;
  std::memcpy(&bits, &v, sizeof bits);
  std::memcpy(&largest_bits, &largest, sizeof largest_bits);
  // Magnitudes of non-negative doubles, NaN and infinity included, order as
  // their bit patterns do.
  return (bits & 0x7fffffffffffffffu) <= largest_bits;
}

/// `v` in float when float holds it, else 0: a value the survey can compare
/// without raising anything, the bad one being flagged apart.
template <class T>
inline float float_or_zero(T v) {
  const T safe = holds_in_float(v) ? v : T(0);
  return static_cast<float>(safe);
}

/// A finite `v` in float, beyond float's range taken as its largest value
/// of that sign (where the conversion would overflow): bounds that compare
/// with every float as the infinity would.
inline float float_clamped(double v) {
  constexpr double largest = std::numeric_limits<float>::max();
  return static_cast<float>(v < -largest ? -largest : (v > largest ? largest : v));
}

}  // namespace vismo::detail
