#pragma once
/// \file
/// Jensen's photon path, event by event (rendering-notes, "Photon maps"): a photon that hits a
/// surface with a diffuse lobe leaves a `deposit` there (the power it arrives with) and goes on
/// by the BSDF (`bsdf_policy`, importance transport: power is not scaled by eta^2); mirror and
/// dielectric events only redirect it; Russian roulette by the BSDF's lobe probabilities ends it.
/// Conventions:
/// - a path's `direction` is the way it travels (into the surface it hits next); the BSDF gets
///   wo = -direction, pointing back to where the photon came from;
/// - a deposit's fields follow core/deposit.hpp: `bounces` counts the events before it,
///   `specular_path` says every one of them was a mirror or dielectric event;
/// - `jensen_map::global` keeps every deposit (L (S|D)* D); `jensen_map::caustic` keeps only those
///   after one or more specular events (L S+ D), and its paths stop at their first diffuse lobe,
///   after which no deposit can be a caustic one (so a caustic pass's photons are those of a global
///   pass, cut short: the same caustic deposits in distribution).
#include <photon/core/deposit.hpp>
#include <photon/math/optics.hpp>
#include <photon/math/vec.hpp>
#include <photon/random/uniform_random_source.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/material.hpp>
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/bsdf_policy.hpp>

#include <cstdint>
#include <limits>

namespace photon {

/// Which photon map a pass fills.
enum class jensen_map : std::uint8_t {
    caustic, ///< L S+ D: deposits after specular events only
    global,  ///< every deposit
};

/// How a Jensen path ended.
enum class jensen_end : std::uint8_t {
    absorbed,     ///< Russian roulette ended it (or, caustic pass, it took a diffuse lobe)
    escaped,      ///< it hit nothing
    bounce_limit, ///< it passed max_bounce events
    non_finite,   ///< a hit point or power was not finite (never deposited)
};

/// A photon on its way: where it is, where it goes, what it carries and what it has met.
struct jensen_path {
    dvec3 position{0.0};
    dvec3 direction{0.0, 0.0, -1.0};
    dvec3 power{0.0};
    int bounces = 0;           ///< events so far
    bool specular_path = true; ///< every event so far was specular
};

/// What the path does at each hit: deposit (when the surface has a diffuse lobe and the map wants
/// it), then scatter by the BSDF or stop. `at_hit` returns false when the path ends there.
template <bsdf_policy Bsdf>
struct jensen_events {
    Bsdf bsdf{};
    jensen_map map = jensen_map::global;

    /// The event at hit h of material m; deposits go to `sink(const deposit&)`.
    template <class Hit, uniform_random_source Rng, class Sink>
    [[nodiscard]] bool at_hit(jensen_path& path, const Hit& h, const material& m, Rng& rng, Sink&& sink,
                              jensen_end& end) const {
        const dvec3 n(h.normal);
        if (bsdf.has_diffuse(m) && (map == jensen_map::global || (path.bounces > 0 && path.specular_path))) {
            const dvec3 point(h.point);
            if (!is_finite(point) || !is_finite(path.power)) {
                end = jensen_end::non_finite;
                return false;
            }
            deposit d;
            d.position = point;
            d.direction = glm::vec3(path.direction);
            d.normal = glm::vec3(n);
            d.power = glm::vec3(path.power);
            d.surface = static_cast<std::uint32_t>(h.surface);
            d.bounces = static_cast<std::uint16_t>(std::min(path.bounces, int(std::numeric_limits<std::uint16_t>::max())));
            d.specular_path = path.specular_path;
            sink(d);
        }
        const double u_lobe = rng.uniform();
        const glm::dvec2 u_dir{rng.uniform(), rng.uniform()};
        const auto s = bsdf.sample(m, -path.direction, n, u_lobe, u_dir, transport_mode::importance);
        if (!s || (map == jensen_map::caustic && !s->specular())) {
            end = jensen_end::absorbed;
            return false;
        }
        path.power *= s->weight;
        path.specular_path = path.specular_path && s->specular();
        ++path.bounces;
        path.position = spawn_origin(h, s->wi); // off the surface, to the side wi goes
        path.direction = s->wi;
        return true;
    }
};

/// Walks one Jensen path through `scene` until it ends, handing each deposit to `sink`. At most
/// `max_bounce` + 1 hits are met (the spec tracer's bound: a path with bounce > max_bounce stops).
template <traceable_scene Scene, bsdf_policy Bsdf, uniform_random_source Rng, class Sink>
[[nodiscard]] jensen_end jensen_walk(const Scene& scene, const jensen_events<Bsdf>& events, jensen_path path,
                                     Rng& rng, int max_bounce, Sink&& sink) {
    jensen_end end = jensen_end::absorbed;
    for (;;) {
        if (path.bounces > max_bounce) return jensen_end::bounce_limit;
        const auto h = scene.closest_hit(ray_t(path.position, path.direction));
        if (!h) return jensen_end::escaped;
        if (!events.at_hit(path, *h, scene.material_at(*h), rng, sink, end)) return end;
    }
}

} // namespace photon
