#pragma once
/// \file
/// Stream keys. A keyed run gives every photon its own random stream, opened from a hash of
/// (seed, light, photon index), as pbrt-v4 keys its samples by pixel and sample index: what photon
/// i draws then depends on nothing but its key, not on the thread that traces it nor on when.
#include <cstdint>

namespace photon {

/// SplitMix64's finaliser: a bijective 64-bit mix (Steele, Lea and Flood 2014).
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// The 64-bit key of photon `index` of light `light` in a run with `seed`: SplitMix64's output
/// number `index` (mix64 of base + (index + 1) * golden) on a base hashed from (seed, light). The
/// base does not depend on the index, so a loop over photons computes it once: one mix a photon.
/// mix64 is a bijection, so within a light distinct indices have distinct keys. The tracer tags
/// the global pass by setting the index's top bit, so the two passes never share a stream.
[[nodiscard]] constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint32_t light,
                                                 std::uint64_t index) noexcept {
    constexpr std::uint64_t golden = 0x9e3779b97f4a7c15ULL; // SplitMix64's increment
    const std::uint64_t base = mix64(seed ^ mix64((std::uint64_t(light) << 40) ^ 0x5851f42d4c957f2dULL));
    return mix64(base + (index + 1) * golden);
}

} // namespace photon
