#pragma once
// The filter state (α) as the batched cores hold it between steps: IEEE half precision, rounded to
// nearest even. The CUDA core converts with the card's own instructions (__floats2half2_rn,
// __half22float2); the CPU core with these, which give the same bits for every value α can take
// (finite, non-negative, below half's largest, 65504) and which the compiler turns into whole
// SIMD vectors in both of the CPU core's builds (GCC 12 converts _Float16 one value at a time).
// Plain integer and float operations, no branch: both cases computed, one kept by a bit mask (a
// conditional select of float results stops GCC's vectorizer).

#include <bit>
#include <cstdint>

namespace navint::kernels {

/// The half-precision bits nearest x (ties to even), for finite x with 0 ≤ x < 65520.
inline __attribute__((always_inline)) std::uint16_t half_bits(float x) {
    const auto f = std::bit_cast<std::uint32_t>(x);
    // x ≥ 2⁻¹⁴ (a normal half): the 13 low mantissa bits dropped, rounded to nearest even (a carry
    // runs into the exponent as it should), the exponent rebiased from 127 to 15.
    const std::uint32_t normal = ((f + 0x0FFFU + ((f >> 13U) & 1U)) >> 13U) - (112U << 10U);
    // x < 2⁻¹⁴ (subnormal or zero): the nearest multiple of 2⁻²⁴, found by float's own rounding
    // (ties to even) where 2²³ + x·2²⁴ has a unit last place; 1024 where it rounds up to 2⁻¹⁴,
    // which is that normal half's bits.
    const std::uint32_t subnormal = std::bit_cast<std::uint32_t>(x * 0x1p24F + 0x1p23F) - 0x4B000000U;
    const std::uint32_t is_subnormal = 0U - static_cast<std::uint32_t>(f < 0x38800000U);  // all ones or zero
    return static_cast<std::uint16_t>((subnormal & is_subnormal) | (normal & ~is_subnormal));
}

/// The value of half-precision bits h (non-negative: the sign bit clear; not infinity or NaN).
inline __attribute__((always_inline)) float half_value(std::uint16_t h) {
    const std::uint32_t bits = h;
    const std::uint32_t normal = (bits << 13U) + (112U << 23U);
    const auto subnormal = std::bit_cast<std::uint32_t>(static_cast<float>(bits & 0x3FFU) * 0x1p-24F);
    const std::uint32_t is_subnormal = 0U - static_cast<std::uint32_t>((bits & 0x7C00U) == 0);  // all ones or zero
    return std::bit_cast<float>((subnormal & is_subnormal) | (normal & ~is_subnormal));
}

}  // namespace navint::kernels
