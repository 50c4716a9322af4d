#pragma once
/// \file
/// The assignment's two path rules as event policies over the one walk (walk.hpp), as spec-notes
/// specifies them; directions and normals follow path_event.hpp's conventions.
/// - `caustic_events`: light -> transmissive+ -> opaque surface. A photon refracts through every
///   transmissive object it meets (mirrored on total internal reflection) and sticks on the first
///   opaque surface after at least one bounce; an opaque first hit discards it
///   (`path_end::opaque_first_hit`). It draws no random number.
/// - `roulette_events`: at each hit, Russian roulette on r = genrand(0, 1): r < Kd diffuse
///   bounce, Kd <= r < Kd + Ks mirror bounce, otherwise it sticks. Global photons never transmit.
/// Both record the stuck photon (one record per path at most) with `stick_here`.
#include <photon/math/optics.hpp>
#include <photon/random/direction_sampler.hpp>
#include <photon/random/uniform_random_source.hpp>
#include <photon/trace/flux_policy.hpp>
#include <photon/trace/path_event.hpp>
#include <photon/trace/refraction_policy.hpp>

#include <optional>

namespace photon {

/// The spec caustic rule over a refraction policy (kept by pointer: it must outlive this).
template <refraction_policy Refraction>
struct caustic_events {
    const Refraction* refraction;

    template <class Hit, class Rng, record_sink<photon_t> Sink>
    [[nodiscard]] event_step at_event(const path_event<Hit>& e, Rng&, Sink& out) const {
        if (e.material.transmissive()) {
            const dvec3 u = e.photon.direction();
            const dvec3 n(e.hit.normal);
            if (const std::optional<dvec3> t = refraction->transmit(u, n, e.material.ior))
                return event_step::scatter(*t, e.photon.power(), scatter_kind::specular_transmission);
            return event_step::scatter(reflect(u, n), e.photon.power(), scatter_kind::specular_reflection);
        }
        if (e.path.bounce == 0) return event_step::stop(path_end::opaque_first_hit);
        return event_step::stop(stick_here(e, out));
    }
};

/// The spec global rule (Russian roulette) over a direction sampler and a flux policy (kept by
/// pointer: they must outlive this).
template <class Directions, flux_policy Flux>
struct roulette_events {
    const Directions* directions;
    const Flux* flux;

    template <class Hit, uniform_random_source Rng, record_sink<photon_t> Sink>
    [[nodiscard]] event_step at_event(const path_event<Hit>& e, Rng& rng, Sink& out) const {
        static_assert(direction_sampler<Directions, Rng>,
                      "photon::roulette_events: Directions must satisfy photon::direction_sampler");
        const material& m = e.material;
        // Half-open intervals decide the ties the assignment's strict comparisons leave open.
        const double roulette = genrand(rng, 0.0, 1.0);
        const dvec3 u = e.photon.direction();
        const dvec3 n(e.hit.normal);
        if (roulette < m.kd())
            return event_step::scatter(directions->diffuse(rng, n, u), flux->after_diffuse(e.photon.power(), m),
                                       scatter_kind::diffuse);
        if (roulette < m.kd() + m.ks())
            return event_step::scatter(reflect(u, n), flux->after_specular(e.photon.power(), m),
                                       scatter_kind::specular_reflection);
        return event_step::stop(stick_here(e, out));
    }
};

} // namespace photon
