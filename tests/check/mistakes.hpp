#pragma once
/// \file
/// Simulations of the mistakes seen in public implementations of the assignment (spec-notes, "Not
/// reproduced"), so that the tests can show photon-check names each one, alone or combined. Used
/// only by tests/check. Each is a policy plugged into the library's own tracer, never a copy of it:
/// - Snell's law where the spec changes the sign, photons emitted downward only: a refraction and a
///   direction policy (`spec_bundle::with_refraction<...>`, `with_directions<...>`);
/// - plane hits in front of the image plane (z > 0) ignored: a scene wrapper;
/// - a distance cap checked before the segment is added, caustic photons stuck at an opaque first
///   hit, a reflect() that returns the negated mirror direction: `mistaken_events`, an event policy
///   (trace/event_policy.hpp) wrapped around the spec rule of either kind, over the one walk.
/// `struct mistakes` switches any combination of the six on (support.hpp's `mistaken_run`); with
/// every switch off it stores exactly what `photon_tracer<Scene, spec_bundle>` stores (tested).
#include <simulated.hpp>

#include <photon/math/optics.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/trace/bundles.hpp>
#include <photon/trace/path_event.hpp>
#include <photon/trace/tracer.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace photon::test {

/// Snell's law with the spec's indices (eta = n1 / ior entering, n1 * ior leaving): the course's
/// ray-tracer formula `(n1/n2)(u - (u.N)N) - cos_theta2 N` used for photons, without the sign
/// change the assignment asks for. Written out here rather than taken from the library.
struct course_snell_refraction {
    double n_outside = course_outside_index;

    [[nodiscard]] std::optional<dvec3> transmit(const dvec3& u, const dvec3& normal, double ior) const noexcept {
        const bool entering = glm::dot(u, normal) < 0.0;
        const dvec3 n = entering ? normal : -normal;
        const double eta = entering ? n_outside / ior : n_outside * ior;
        const double u_dot_n = glm::dot(u, n);
        const double radicand = 1.0 - eta * eta * (1.0 - u_dot_n * u_dot_n);
        if (radicand < 0.0) return std::nullopt;
        return glm::normalize(eta * (u - u_dot_n * n) - std::sqrt(radicand) * n);
    }
};
static_assert(refraction_policy<course_snell_refraction>);

/// The spec directions, but every emitted photon forced downward (y = -|y|), as an implementation
/// that "fixed" the hemisphere routine toward the floor would; and a scene whose planes are
/// invisible where z > 0 (an implementation that rejected such hits). photon-check simulates
/// both itself, to explain them away (tools/photon-check/simulated.hpp): the same types.
using downward_directions = check::downward_emission;
template <class Scene>
using front_blind_scene = check::front_blind<Scene>;

/// Which of the six simulated mistakes to make (any combination).
struct mistakes {
    /// Refract with the course's Snell's law instead of the spec's sign change.
    bool snell_refraction = false;
    /// Emit every photon downward (y = -|y|).
    bool downward_emission = false;
    /// Ignore plane hits in front of the image plane (z > 0).
    bool front_plane_hits_ignored = false;
    /// Store a caustic photon at an opaque first hit instead of discarding it.
    bool opaque_first_hit_sticks = false;
    /// Reflect to `-(u - 2 (u.n) n)` instead of `u - 2 (u.n) n` (mirror bounces and TIR).
    bool negated_reflect = false;
    /// Discard a photon once the distance it has travelled exceeds this, testing before the
    /// segment to the current hit is added (so the last segment is never capped). Infinity: no cap.
    double distance_cap_before_segment = std::numeric_limits<double>::infinity();
};

/// The event-level mistakes (cap, opaque first hit, negated reflect) around a spec rule `Inner`
/// (`caustic_events` or `roulette_events`); the other three live in the policies and scene.
template <class Inner>
struct mistaken_events {
    Inner inner; ///< the spec rule
    mistakes m;  ///< which mistakes to make

    /// The spec rule's answer, with the event-level mistakes of `m` made.

    template <class Hit, class Rng, class Sink>
    [[nodiscard]] event_step at_event(const path_event<Hit>& e, Rng& rng, Sink& out) const {
        // The capped implementation tests at the top of each bounce, before it adds the segment to
        // this hit and before it draws anything: the path's length so far is the one to test.
        if (e.path.distance > m.distance_cap_before_segment) return event_step::stop(path_end::bounce_limit);
        event_step step = inner.at_event(e, rng, out);
        if (m.opaque_first_hit_sticks && step.stops && step.end == path_end::opaque_first_hit)
            return event_step::stop(stick_here(e, out));
        if (m.negated_reflect && !step.stops && step.kind == scatter_kind::specular_reflection)
            step.direction = -step.direction;
        return step;
    }
};

/// Positions of n caustic then n global photons from the spec tracer over Scene with Bundle, with
/// the event-level mistakes of `m` (in one srand(seed) sequence, caustic pass first, as the spec).
template <class Bundle, class Scene>
std::pair<std::vector<dvec3>, std::vector<dvec3>> mistaken_positions(const Scene& s, const mistakes& m,
                                                                     std::size_t n, std::uint64_t seed) {
    photon_tracer<Scene, Bundle> tracer(s, {.seed = seed});
    using caustic_rule = decltype(tracer.caustic_policy());
    using global_rule = decltype(tracer.global_policy());
    std::pair<std::vector<dvec3>, std::vector<dvec3>> out;
    const auto caustic = tracer.shoot_with(photon_kind::caustic, n, mistaken_events<caustic_rule>{tracer.caustic_policy(), m});
    for (const auto& p : caustic.photons) out.first.push_back(p.position());
    const auto global = tracer.shoot_with(photon_kind::global, n, mistaken_events<global_rule>{tracer.global_policy(), m});
    for (const auto& p : global.photons) out.second.push_back(p.position());
    return out;
}

/// `mistaken_positions` over `scene`, blind to its front plane hits when `m` says so.
template <class Bundle, class Scene>
std::pair<std::vector<dvec3>, std::vector<dvec3>> mistaken_positions_in(const Scene& scene, const mistakes& m,
                                                                        std::size_t n, std::uint64_t seed) {
    if (m.front_plane_hits_ignored) return mistaken_positions<Bundle>(front_blind_scene<Scene>(scene), m, n, seed);
    return mistaken_positions<Bundle>(scene, m, n, seed);
}

/// Every combination of `m` over `scene`: the bundle's refraction and emission chosen from it.
template <class Scene>
std::pair<std::vector<dvec3>, std::vector<dvec3>> mistaken_shoot(const Scene& scene, const mistakes& m,
                                                                 std::size_t n, std::uint64_t seed) {
    using snell = spec_bundle::with_refraction<course_snell_refraction>;
    if (m.snell_refraction)
        return m.downward_emission
                   ? mistaken_positions_in<snell::with_directions<downward_directions>>(scene, m, n, seed)
                   : mistaken_positions_in<snell>(scene, m, n, seed);
    return m.downward_emission
               ? mistaken_positions_in<spec_bundle::with_directions<downward_directions>>(scene, m, n, seed)
               : mistaken_positions_in<spec_bundle>(scene, m, n, seed);
}

} // namespace photon::test
