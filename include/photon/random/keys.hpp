#pragma once
/// \file
/// Stream keys. A keyed run gives every photon its own random stream, opened from a hash of its
/// `stream_id` (seed, light, pass, iteration, photon index), as pbrt-v4 keys its samples by pixel
/// and sample index: what photon i draws then depends on nothing but its id, not on the thread that
/// traces it nor on when.
///
/// Field ranges and the hash (`stream_key`), chosen so that the keys of the first photon passes
/// are the very ones they always were:
/// - `index` < 2^63: the photon's emission index within its light, pass and iteration. A process
///   of a sharded run (MPI) traces a block of indices [first, first + count) of the same ids;
/// - `pass`: caustic or global, kept in the index's top bit (the global pass is index + 2^63);
/// - `iteration` < 2^40: 0 for a one-shot photon pass; SPPM's iteration i > 0 opens other streams
///   (it goes into the light's base word with the light, so iteration 0 is the old key);
/// - `light` < 2^24: the light's index in the scene.
/// Within these ranges distinct ids give distinct (base, counter) pairs.
#include <cstdint>

namespace photon {

/// SplitMix64's finaliser: a bijective 64-bit mix (Steele, Lea and Flood 2014).
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// Which photon pass a stream belongs to.
enum class stream_pass : std::uint8_t {
    caustic = 0, ///< the caustic pass (and any single-pass run)
    global = 1,  ///< the global pass
};

/// Everything that names one photon's random stream (see the file comment for the ranges).
struct stream_id {
    std::uint64_t seed = 1;                     ///< the run's seed
    std::uint32_t light = 0;                    ///< the light's index
    stream_pass pass = stream_pass::caustic;    ///< which photon pass
    std::uint64_t iteration = 0;                ///< SPPM iteration (0: a one-shot pass)
    std::uint64_t index = 0;                    ///< emission index within (light, pass, iteration)

    friend constexpr bool operator==(const stream_id&, const stream_id&) noexcept = default;
};

/// The base word of a (seed, light, iteration): the key of index i is SplitMix64's output number
/// i on this base, so a loop over photons computes it once (`stream_key_from(base, counter)`).
[[nodiscard]] constexpr std::uint64_t stream_base(std::uint64_t seed, std::uint32_t light,
                                                  std::uint64_t iteration = 0) noexcept {
    // The light in bits 40..63, the iteration in bits 0..39: iteration 0 is the one-shot key.
    return mix64(seed ^ mix64(((std::uint64_t(light) << 40) | iteration) ^ 0x5851f42d4c957f2dULL));
}

/// The 64-bit counter of an index in a pass: the index, with the pass in the top bit.
[[nodiscard]] constexpr std::uint64_t stream_counter(stream_pass pass, std::uint64_t index) noexcept {
    return index | (std::uint64_t(pass == stream_pass::global) << 63);
}

/// SplitMix64's output number `counter` on `base`: mix64(base + (counter + 1) * golden). mix64 is
/// a bijection, so on one base distinct counters have distinct keys.
[[nodiscard]] constexpr std::uint64_t stream_key_from(std::uint64_t base, std::uint64_t counter) noexcept {
    constexpr std::uint64_t golden = 0x9e3779b97f4a7c15ULL; // SplitMix64's increment
    return mix64(base + (counter + 1) * golden);
}

/// The 64-bit key of a stream id.
[[nodiscard]] constexpr std::uint64_t stream_key(const stream_id& id) noexcept {
    return stream_key_from(stream_base(id.seed, id.light, id.iteration), stream_counter(id.pass, id.index));
}

/// The key of photon `index` of light `light` in the caustic pass of iteration 0; the global pass's
/// photon i has the key of index i + 2^63 here (`stream_counter`).
[[nodiscard]] constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint32_t light,
                                                 std::uint64_t index) noexcept {
    return stream_key_from(stream_base(seed, light), index);
}

static_assert(stream_key(stream_id{7, 2, stream_pass::global, 0, 5}) == stream_key(7, 2, 5 | (1ULL << 63)),
              "the global pass keeps the key of the top-bit index");

} // namespace photon
