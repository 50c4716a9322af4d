#pragma once
/// \file
/// The random-number policy. A `uniform_random_source` gives doubles in [0, 1] through
/// `uniform()`; the spec's `genrand(lo, hi)` is built on it. A `keyed_random_source` can also start
/// an independent stream for a `stream_id` (seed, light, pass, iteration, photon index), as pbrt-v4 keys its samples, so
/// that what a photon draws does not depend on which thread traces it or when.
#include <photon/random/keys.hpp>

#include <concepts>
#include <cstdint>

namespace photon {

/// A source of uniform doubles in [0, 1], constructible from a seed.
template <class R>
concept uniform_random_source = std::constructible_from<R, std::uint64_t> &&
                                requires(R& r) {
                                    { r.uniform() } -> std::same_as<double>;
                                };

/// A uniform source that can open the stream of one photon, named by its `stream_id` (keys.hpp).
template <class R>
concept keyed_random_source = uniform_random_source<R> && requires(const stream_id& id) {
    { R::keyed(id) } -> std::same_as<R>;
};

/// The assignment's `genrand(lo, hi)`: `uniform() * hi + lo`. It is right only for lo = 0, which
/// every call in the spec uses; it is reproduced as written.
template <uniform_random_source R>
[[nodiscard]] inline double genrand(R& rng, double lo, double hi) {
    return rng.uniform() * hi + lo;
}

} // namespace photon
