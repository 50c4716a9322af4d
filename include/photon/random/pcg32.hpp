#pragma once
/// \file
/// `pcg32`: O'Neill's PCG XSH RR 64/32 generator (a 64-bit LCG with a permuted 32-bit output),
/// the physical bundle's RNG. `keyed(stream_id)` picks the generator's stream from a hash
/// of the key, so every photon owns an independent sequence.
#include <photon/random/keys.hpp>
#include <photon/random/uniform_random_source.hpp>

#include <cstdint>

namespace photon {

/// PCG32 with a selectable stream.
class pcg32 {
public:
    explicit constexpr pcg32(std::uint64_t seed = 1, std::uint64_t stream = 0x14057b7ef767814fULL) noexcept
        : increment_((stream << 1) | 1u) {
        state_ = 0;
        next();
        state_ += seed;
        next();
    }

    /// The generator of one photon's stream.
    [[nodiscard]] static constexpr pcg32 keyed(const stream_id& id) noexcept { return from_key(stream_key(id)); }
    /// The generator of photon `index` of light `light` in the caustic pass of iteration 0.
    [[nodiscard]] static constexpr pcg32 keyed(std::uint64_t seed, std::uint32_t light,
                                               std::uint64_t index) noexcept {
        return from_key(stream_key(seed, light, index));
    }

    /// The next 32 random bits.
    constexpr std::uint32_t next() noexcept {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + increment_;
        const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rot = static_cast<std::uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }

    /// A double in [0, 1): 53 random bits.
    constexpr double uniform() noexcept {
        const std::uint64_t bits = (std::uint64_t(next()) << 21) ^ (std::uint64_t(next()) >> 11);
        return static_cast<double>(bits & ((1ULL << 53) - 1)) * 0x1.0p-53;
    }

private:
    static constexpr pcg32 from_key(std::uint64_t key) noexcept { return pcg32(mix64(key), key); }

    std::uint64_t state_;
    std::uint64_t increment_;
};

static_assert(keyed_random_source<pcg32>);

} // namespace photon
