#pragma once
/// \file
/// `jensen_events<Bsdf>`: Jensen's photon path as an event policy over the one walk (walk.hpp;
/// rendering-notes, "Photon maps"). A photon that hits a surface with a diffuse lobe leaves a
/// `deposit` there (the power it arrives with) and goes on by the BSDF (`bsdf_policy`, importance
/// transport: power is not scaled by eta^2); mirror and dielectric events only redirect it;
/// Russian roulette by the BSDF's lobe probabilities ends it (`path_end::absorbed`).
/// Conventions (path_event.hpp, core/deposit.hpp):
/// - the photon's direction is the way it travels (into the surface it hits); the BSDF gets
///   wo = -direction, pointing back to where the photon came from, and the unflipped normal;
/// - a deposit's `bounces` is the path's bounce number (events before it) and `specular_path` the
///   path's specular flag (every earlier event a mirror or dielectric one);
/// - `photon_kind::global` keeps every deposit (L (S|D)* D); `photon_kind::caustic` only those after
///   one or more specular events (L S+ D), and its paths stop at their first diffuse lobe, after
///   which no deposit could be a caustic one: a caustic pass's photons are a global pass's, cut
///   short, and leave the same caustic deposits in distribution.
#include <photon/core/deposit.hpp>
#include <photon/math/vec.hpp>
#include <photon/random/uniform_random_source.hpp>
#include <photon/trace/bsdf_policy.hpp>
#include <photon/trace/pass_stats.hpp>
#include <photon/trace/path_event.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>

namespace photon {

/// The scatter kind of a BSDF lobe, for the walk's path flags.
[[nodiscard]] constexpr scatter_kind scatter_kind_of(bsdf_lobe lobe) noexcept {
    switch (lobe) {
    case bsdf_lobe::diffuse: return scatter_kind::diffuse;
    case bsdf_lobe::transmission: return scatter_kind::specular_transmission;
    case bsdf_lobe::mirror:
    case bsdf_lobe::reflection: break;
    }
    return scatter_kind::specular_reflection;
}

/// Deposit at every diffuse event and go on by the BSDF (see the file comment).
template <bsdf_policy Bsdf>
struct jensen_events {
    Bsdf bsdf{};
    photon_kind map = photon_kind::global; ///< which map's deposits to record

    /// The event: deposit into `out` when the surface has a diffuse lobe and the map wants it,
    /// then scatter by the BSDF or stop.
    template <class Hit, uniform_random_source Rng, record_sink<deposit> Sink>
    [[nodiscard]] event_step at_event(const path_event<Hit>& e, Rng& rng, Sink& out) const {
        const dvec3 n(e.hit.normal);
        const dvec3 u = e.photon.direction();
        if (bsdf.has_diffuse(e.material) && (map == photon_kind::global || (e.path.bounce > 0 && e.path.specular))) {
            const dvec3 point(e.hit.point);
            if (!is_finite(point) || !is_finite(e.photon.power())) return event_step::stop(path_end::non_finite);
            deposit d;
            d.position = point;
            d.direction = glm::vec3(u);
            d.normal = glm::vec3(n);
            d.power = glm::vec3(e.photon.power());
            d.surface = static_cast<std::uint32_t>(e.hit.surface);
            d.bounces = static_cast<std::uint16_t>(std::min(e.path.bounce, int(std::numeric_limits<std::uint16_t>::max())));
            d.specular_path = e.path.specular;
            out.push_back(d);
        }
        const double u_lobe = rng.uniform();
        const glm::dvec2 u_dir{rng.uniform(), rng.uniform()};
        const auto s = bsdf.sample(e.material, -u, n, u_lobe, u_dir, transport_mode::importance);
        if (!s || (map == photon_kind::caustic && !s->specular())) return event_step::stop(path_end::absorbed);
        return event_step::scatter(s->wi, e.photon.power() * s->weight, scatter_kind_of(s->lobe));
    }
};

} // namespace photon
