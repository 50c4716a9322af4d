#pragma once
/// \file
/// Policy bundles. A bundle names one policy of each kind; `spec_bundle` reproduces the
/// assignment, quirks included, `physical_bundle` does what a physically based renderer would.
/// Mix them with the `with_*` members, e.g.
/// `photon::spec_bundle::with_refraction<photon::snell_refraction>`.
#include <photon/random/directions.hpp>
#include <photon/random/glibc_rand.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/store/storage.hpp>
#include <photon/trace/flux.hpp>
#include <photon/trace/refraction.hpp>

namespace photon {

/// One policy of each kind: random numbers, direction sampling, refraction, storage, flux.
template <uniform_random_source Rng, class Directions, refraction_policy Refraction,
          photon_storage Storage, flux_policy Flux>
struct policy_bundle {
    static_assert(direction_sampler<Directions, Rng>,
                  "photon::policy_bundle: Directions must satisfy photon::direction_sampler");
    using rng = Rng;
    using directions = Directions;
    using refraction = Refraction;
    using storage = Storage;
    using flux = Flux;

    template <class R> using with_rng = policy_bundle<R, Directions, Refraction, Storage, Flux>;
    template <class D> using with_directions = policy_bundle<Rng, D, Refraction, Storage, Flux>;
    template <class R> using with_refraction = policy_bundle<Rng, Directions, R, Storage, Flux>;
    template <class S> using with_storage = policy_bundle<Rng, Directions, Refraction, S, Flux>;
    template <class F> using with_flux = policy_bundle<Rng, Directions, Refraction, Storage, F>;
};

/// The assignment: glibc `rand()`, its "hemisphere" directions, sign-changed refraction, the
/// vector of pointers, constant power (100, 100, 100).
using spec_bundle = policy_bundle<spec_rand, spec_directions, spec_refraction, pointer_storage, spec_flux>;

/// Physically based: PCG32, uniform-sphere emission and cosine-weighted diffuse bounces, Snell's
/// law with TIR (outside index 1), contiguous storage, power = light power / photons emitted.
using physical_bundle =
    policy_bundle<pcg32, physical_directions, snell_refraction, contiguous_storage, physical_flux>;

} // namespace photon
