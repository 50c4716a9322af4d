#pragma once
/// \file
/// Direction samplers: the policy that picks a photon's direction when a light emits it
/// (`emit`) and after a diffuse bounce (`diffuse`). Every direction returned is unit and points
/// away from the point it starts at. `normal` is the unit geometric normal at the bounce,
/// `incoming` the unit direction the photon arrived with.
#include <photon/math/vec.hpp>
#include <photon/random/direction_sampler.hpp>
#include <photon/random/uniform_random_source.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace photon {

/// The assignment's "hemisphere" routine, unnormalised: azimuth A then elevation E, each
/// genrand(0, 2 pi); dir = (-sinA cosE, sinE, cosA cosE), vup = (sinA sinE, cosE, -cosA sinE);
/// returns dir + vup, whose length is sqrt(2) (dir and vup are orthonormal). Normalised it is
/// (-sinA cos phi, sin phi, cosA cos phi) with phi = E + pi/4: the whole sphere, with y following
/// the arcsine law (crowding the poles), not turned toward any normal.
template <uniform_random_source Rng>
[[nodiscard]] dvec3 genrand_hemisphere(Rng& rng) {
    const double azimuth = genrand(rng, 0.0, 2.0 * std::numbers::pi);
    const double elevation = genrand(rng, 0.0, 2.0 * std::numbers::pi);
    const double sin_a = std::sin(azimuth), sin_e = std::sin(elevation);
    const double cos_a = std::cos(azimuth), cos_e = std::cos(elevation);
    const dvec3 dir{-sin_a * cos_e, sin_e, cos_a * cos_e};
    const dvec3 vup{sin_a * sin_e, cos_e, -cos_a * sin_e};
    return dir + vup;
}

/// A uniform direction on the unit sphere (z = 1 - 2u, azimuth 2 pi v; pbrt-v4's SampleUniformSphere).
template <uniform_random_source Rng>
[[nodiscard]] dvec3 uniform_sphere(Rng& rng) {
    const double z = 1.0 - 2.0 * rng.uniform();
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = 2.0 * std::numbers::pi * rng.uniform();
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// An orthonormal basis (t, b, n) around the unit vector n (Duff et al. 2017, "Building an
/// orthonormal basis, revisited").
struct frame {
    dvec3 t, b, n;

    [[nodiscard]] static frame around(const dvec3& n) noexcept {
        const double sign = std::copysign(1.0, n.z);
        const double a = -1.0 / (sign + n.z);
        const double c = n.x * n.y * a;
        return {{1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x}, {c, sign + n.y * n.y * a, -n.y}, n};
    }
    /// Local (x, y, z) to world.
    [[nodiscard]] dvec3 to_world(const dvec3& v) const noexcept { return v.x * t + v.y * b + v.z * n; }
};

/// A cosine-weighted direction about the unit normal n (density cos(theta) / pi), by Malley's
/// method: a uniform point on the unit disk lifted to the hemisphere.
template <uniform_random_source Rng>
[[nodiscard]] dvec3 cosine_hemisphere(Rng& rng, const dvec3& n) {
    const double r = std::sqrt(rng.uniform());
    const double phi = 2.0 * std::numbers::pi * rng.uniform();
    const double x = r * std::cos(phi), y = r * std::sin(phi);
    const double z = std::sqrt(std::max(0.0, 1.0 - x * x - y * y));
    return glm::normalize(frame::around(n).to_world({x, y, z}));
}

/// Spec: the assignment's routine, normalised, for emission and for diffuse bounces alike (not
/// oriented: half the diffuse directions go into the surface).
struct spec_directions {
    template <uniform_random_source Rng>
    [[nodiscard]] dvec3 emit(Rng& rng) const { return glm::normalize(genrand_hemisphere(rng)); }
    template <uniform_random_source Rng>
    [[nodiscard]] dvec3 diffuse(Rng& rng, const dvec3&, const dvec3&) const {
        return glm::normalize(genrand_hemisphere(rng));
    }
};

/// Physical: uniform-sphere emission (an isotropic point light); diffuse bounces cosine-weighted
/// about the normal on the side the photon came from (Lambert's law).
struct physical_directions {
    template <uniform_random_source Rng>
    [[nodiscard]] dvec3 emit(Rng& rng) const { return uniform_sphere(rng); }
    template <uniform_random_source Rng>
    [[nodiscard]] dvec3 diffuse(Rng& rng, const dvec3& normal, const dvec3& incoming) const {
        const dvec3 facing = glm::dot(normal, incoming) < 0.0 ? normal : -normal;
        return cosine_hemisphere(rng, facing);
    }
};

} // namespace photon
