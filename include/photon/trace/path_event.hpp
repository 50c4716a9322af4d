#pragma once
/// \file
/// What a path walk (walk.hpp) hands its event policy at each hit, and what the policy answers.
/// Conventions, as everywhere in the tracer:
/// - the photon's direction is the unit direction it travels in; at an event it is the direction
///   it arrived with (pointing into the surface it hit), its origin where the segment started;
/// - the hit's normal is the shape's unit geometric normal, not flipped toward the photon (outward
///   for closed shapes): the photon arrives from the side of sign(-dot(direction, normal));
/// - `path_state::bounce` counts the scattering events before this one (0: the light's direct
///   hit), as `deposit::bounces` does; `specular` is true while every earlier event was specular.
#include <photon/core/photon.hpp>
#include <photon/math/vec.hpp>
#include <photon/scene/material.hpp>
#include <photon/trace/pass_stats.hpp>

#include <concepts>
#include <cstdint>

namespace photon {

/// What a path has done before the current event.
struct path_state {
    int bounce = 0;        ///< scattering events before this one
    bool specular = true;  ///< every earlier event was specular (true at bounce 0)
    double distance = 0.0; ///< length travelled before the segment that ends at this event
};

/// One event of a path: the photon has just hit `hit`, on a surface of material `material`.
template <class Hit>
struct path_event {
    const Hit& hit;                    ///< point, normal, surface index, ray parameter t
    const photon::material& material;  ///< the material at the hit
    photon_t& photon;          ///< the arriving photon: direction and power on arrival
    const path_state& path;    ///< bounce number and path flags
};

/// How a photon leaves a scattering event (it decides the path flags).
enum class scatter_kind : std::uint8_t {
    diffuse,               ///< a diffuse bounce
    glossy,                ///< a glossy (rough) bounce
    specular_reflection,   ///< a mirror bounce (or total internal reflection)
    specular_transmission, ///< a refraction through a dielectric
};

/// True for the mirror and dielectric kinds (a caustic path is light, specular+, diffuse).
[[nodiscard]] constexpr bool is_specular(scatter_kind k) noexcept {
    return k == scatter_kind::specular_reflection || k == scatter_kind::specular_transmission;
}

/// An event policy's answer: scatter the photon (new direction and power) and go on, or stop the
/// path with a reason. Recording is done by the policy itself, into its sink, before it answers.
struct event_step {
    dvec3 direction{0.0};                        ///< scatter: the unit direction it leaves in
    dvec3 power{0.0};                            ///< scatter: the power it leaves with
    scatter_kind kind = scatter_kind::diffuse;   ///< scatter: how it left
    bool stops = false;                          ///< true: the path ends here, with `end`
    path_end end = path_end::stored;             ///< stop: why

    /// Go on from the hit in `direction` with `power`.
    [[nodiscard]] static constexpr event_step scatter(const dvec3& direction, const dvec3& power,
                                                      scatter_kind kind) noexcept {
        return {direction, power, kind, false, path_end::stored};
    }
    /// End the path here.
    [[nodiscard]] static constexpr event_step stop(path_end why) noexcept {
        return {dvec3(0.0), dvec3(0.0), scatter_kind::diffuse, true, why};
    }
};

/// A place a policy records into: the emission's per-photon buffer, a vector, or `no_records`.
template <class S, class Record>
concept record_sink = requires(S& s, const Record& r) { s.push_back(r); };

/// A sink that drops what it is given (tracing one photon for its end only).
struct no_records {
    template <class Record>
    constexpr void push_back(const Record&) const noexcept {}
};

/// The spec's "stick": the photon stops at the hit, keeping its arrival direction and power, and is
/// recorded into `out`; `path_end::non_finite` (nothing recorded) when the point or power is not
/// finite, so no stored photon has a NaN or infinite coordinate.
template <class Hit, record_sink<photon_t> Sink>
path_end stick_here(const path_event<Hit>& e, Sink& out) {
    const dvec3 point(e.hit.point);
    if (!is_finite(point) || !is_finite(e.photon.power())) return path_end::non_finite;
    e.photon.stick(point, e.hit.surface);
    out.push_back(e.photon);
    return path_end::stored;
}

} // namespace photon
