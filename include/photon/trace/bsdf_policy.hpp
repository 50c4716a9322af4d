#pragma once
/// \file
/// The `bsdf_policy` concept: how a surface of a given material scatters light, for photons and
/// camera rays alike (rendering-notes, "Materials as a BSDF"). Conventions, for every model:
/// - `wo` and `wi` are unit directions pointing AWAY from the surface point (pbrt-v4's). For a
///   photon, `wo` is the way back to where it came from (minus its travel direction) and the
///   sampled `wi` is where it goes next; for a camera path, `wo` points to the eye and `wi` toward
///   the light;
/// - `n` is the unit geometric normal as the shape reports it (outward for spheres, the plane's own
///   normal for planes). It is not flipped by the caller: the model works out the side of `wo`.
///   The side `n` points into is the outside (index `n_outside`), the other the inside (`ior`);
/// - `transport_mode` says what the path carries: `radiance` (camera paths: refraction scales it
///   by (eta_i / eta_t)^2, with i the side of `wo`) or `importance` (photons: power is not scaled).
/// - `sample(m, wo, n, u_lobe, u_dir, mode)` takes uniforms in [0, 1): `u_lobe` picks the lobe (or
///   absorption: `std::nullopt`), `u_dir` the direction inside the diffuse lobe. The sample's
///   `weight` is f |cos theta_i| / pdf including the lobe choice: multiply the path's power or
///   throughput by it;
/// - `f(m, wo, wi, n)` and `pdf(m, wo, wi, n)` are those of the non-delta (diffuse) part only:
///   a mirror or a smooth dielectric has no density, so they are never evaluated for it.
#include <photon/math/vec.hpp>
#include <photon/scene/material.hpp>

#include <concepts>
#include <cstdint>
#include <optional>

namespace photon {

/// What a path carries (pbrt-v4's TransportMode).
enum class transport_mode : std::uint8_t {
    radiance,   ///< camera paths: radiance is scaled by (eta_i / eta_t)^2 on refraction
    importance, ///< photons: power crosses an interface unscaled
};

/// The lobe a sample came from.
enum class bsdf_lobe : std::uint8_t {
    diffuse,      ///< Lambert, weight (1 - alpha) rho_d
    mirror,       ///< perfect mirror, weight (1 - alpha) rho_s
    reflection,   ///< the dielectric's Fresnel reflection (total internal reflection included)
    transmission, ///< the dielectric's refraction by Snell's law
};

/// One sampled scattering event.
struct bsdf_sample {
    dvec3 wi{0.0};      ///< the new direction, unit, away from the surface
    dvec3 weight{0.0};  ///< f |cos theta_i| / pdf, the lobe choice included
    double pdf = 0.0;   ///< solid-angle density (diffuse) or discrete probability (delta lobes)
    bsdf_lobe lobe = bsdf_lobe::diffuse;

    /// True for a delta lobe (mirror, dielectric): the event a caustic path is made of.
    [[nodiscard]] constexpr bool specular() const noexcept { return lobe != bsdf_lobe::diffuse; }
};

/// A BSDF model over the course's materials.
template <class B>
concept bsdf_policy = requires(const B& b, const material& m, const dvec3& v, double u, glm::dvec2 u2,
                               transport_mode mode) {
    { b.sample(m, v, v, u, u2, mode) } -> std::same_as<std::optional<bsdf_sample>>;
    { b.f(m, v, v, v) } -> std::same_as<dvec3>;
    { b.pdf(m, v, v, v) } -> std::same_as<double>;
    { b.has_diffuse(m) } -> std::same_as<bool>;
};

} // namespace photon
