#pragma once
/// \file
/// `glibc_rand`: the C library's `rand()` of GNU libc (its default TYPE_3 additive feedback
/// generator, x[i] = x[i-3] + x[i-31] mod 2^32, output x[i] >> 1), written out so that spec runs
/// give the same numbers on every platform as `srand(seed); rand()` gives on glibc.
/// `spec_rand` is the spec's RNG policy over it: `uniform() = rand() / RAND_MAX`, both ends
/// reachable, as the assignment's `genrand` divides.
///
/// Keyed streams (`spec_rand::keyed`, used by parallel runs): the same generator and the same
/// `rand() / RAND_MAX`, but each photon's state words come from SplitMix64's mix of the hash of
/// (seed, light, pass, iteration, photon index) instead of from `srand`. Not `srand(hash)`: a 32-bit seed would give
/// millions of photons thousands of shared streams (the birthday bound), and `srand`'s 310 discarded
/// outputs would cost more than tracing the photon. A keyed run is therefore a different sample
/// from the one `srand(seed)` sequence, with the same distribution.
#include <photon/random/keys.hpp>
#include <photon/random/uniform_random_source.hpp>

#include <array>
#include <cstdint>

namespace photon {

/// glibc's `rand()` sequence after `srand(seed)` (the seed is taken mod 2^32 as `srand` does;
/// seed 0 behaves as 1, as in glibc).
class glibc_rand {
public:
    static constexpr std::int32_t max = 2147483647; ///< RAND_MAX

    explicit constexpr glibc_rand(std::uint32_t seed = 1) noexcept { this->seed(seed); }

    /// Restarts the sequence, like `srand(seed)`.
    constexpr void seed(std::uint32_t seed) noexcept {
        lazy_ = 0;
        std::int32_t word = static_cast<std::int32_t>(seed == 0 ? 1u : seed);
        std::array<std::int32_t, 34> r{};
        r[0] = word;
        for (int i = 1; i < 31; ++i) {
            // 16807 * r mod (2^31 - 1), by Schrage's method exactly as glibc's srandom_r computes it.
            const std::int32_t hi = word / 127773;
            const std::int32_t lo = word % 127773;
            word = 16807 * lo - 2836 * hi;
            if (word < 0) word += 2147483647;
            r[i] = word;
        }
        for (int i = 31; i < 34; ++i) r[i] = r[i - 31];
        for (int i = 0; i < 34; ++i) state_[i] = static_cast<std::uint32_t>(r[i]);
        next_ = 0;
        // glibc discards the first 310 outputs (i = 34 .. 343).
        for (int i = 0; i < 310; ++i) step();
    }

    /// A generator on glibc's recurrence whose 31 live state words are w(m) = low 32 bits of
    /// mix64(key + m * 0x9e3779b97f4a7c15), m = 3..33 (ring positions): the stream of one photon in
    /// a keyed run (in general not a state any `srand` seed reaches). Words 3..30 are first read by
    /// draws 0..27, so they are made when first needed: a photon that draws 2 numbers pays for 5.
    [[nodiscard]] static constexpr glibc_rand from_key(std::uint64_t key) noexcept {
        glibc_rand g(unseeded{});
        g.key_ = key;
        for (unsigned m = 31; m < 34; ++m) g.state_[m] = key_word(key, m);
        g.lazy_ = 28;
        return g;
    }

    /// The next `rand()` value, in [0, RAND_MAX].
    constexpr std::int32_t operator()() noexcept { return static_cast<std::int32_t>(step() >> 1); }

private:
    struct unseeded {};
    explicit constexpr glibc_rand(unseeded) noexcept {}

    // A ring of the last 34 words: x[i] = x[i-31] + x[i-3]; with the ring index k = i mod 34,
    // x[i-31] sits at k+3 and x[i-3] at k+31 (mod 34).
    constexpr std::uint32_t step() noexcept {
        if (lazy_ > 0) [[unlikely]] { // a keyed stream's draws 0..27 first read words 3..30
            state_[next_ + 3] = key_word(key_, next_ + 3);
            --lazy_;
        }
        const std::uint32_t value = state_[(next_ + 3) % 34] + state_[(next_ + 31) % 34];
        state_[next_] = value;
        next_ = (next_ + 1) % 34;
        return value;
    }

    static constexpr std::uint32_t key_word(std::uint64_t key, unsigned m) noexcept {
        return static_cast<std::uint32_t>(mix64(key + m * 0x9e3779b97f4a7c15ULL));
    }

    std::array<std::uint32_t, 34> state_{};
    unsigned next_ = 0;
    unsigned lazy_ = 0;     ///< keyed streams: initial words still to make
    std::uint64_t key_ = 0; ///< keyed streams: the key
};

/// The spec RNG policy: `uniform() = rand() / RAND_MAX` over glibc's sequence.
class spec_rand {
public:
    /// The assignment draws every number of a run from one `srand(seed)` sequence; the tracer
    /// keeps that on one thread unless keyed streams are asked for (see tracer.hpp).
    static constexpr bool single_sequence = true;

    explicit constexpr spec_rand(std::uint64_t seed = 1) noexcept
        : rand_(static_cast<std::uint32_t>(seed)) {}

    /// The keyed stream of one photon (see the file comment).
    [[nodiscard]] static constexpr spec_rand keyed(const stream_id& id) noexcept {
        return spec_rand(glibc_rand::from_key(stream_key(id)));
    }
    /// The keyed stream of photon `index` of light `light` in the caustic pass of iteration 0.
    [[nodiscard]] static constexpr spec_rand keyed(std::uint64_t seed, std::uint32_t light,
                                                   std::uint64_t index) noexcept {
        return spec_rand(glibc_rand::from_key(stream_key(seed, light, index)));
    }

    /// A double in [0, 1], both ends included.
    constexpr double uniform() noexcept {
        return static_cast<double>(rand_()) / static_cast<double>(glibc_rand::max);
    }

    /// The underlying `rand()`.
    constexpr std::int32_t rand() noexcept { return rand_(); }

private:
    explicit constexpr spec_rand(const glibc_rand& r) noexcept : rand_(r) {}
    glibc_rand rand_;
};

static_assert(keyed_random_source<spec_rand>);

} // namespace photon
