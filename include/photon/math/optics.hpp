#pragma once
/// \file
/// Reflection and refraction formulas. Conventions, for every function here:
/// - `u` is the incident direction, unit, pointing the way the photon travels (toward the surface);
/// - `n` is a unit normal on the side the photon comes from: `dot(u, n) < 0` (callers flip the
///   geometric normal when the photon is inside);
/// - `eta` is n1 / n2, the index of the side the photon comes from over the index of the other side;
/// - a refracted direction is returned unit; total internal reflection is `std::nullopt`, never a
///   zero vector (unlike GLM's `refract`).
#include <photon/math/vec.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>

namespace photon {

/// Mirror reflection `u - 2 (u.n) n` (either side of n works: the formula is even in n).
template <std::floating_point T>
[[nodiscard]] constexpr vec3<T> reflect(const vec3<T>& u, const vec3<T>& n) noexcept {
    return u - T(2) * glm::dot(u, n) * n;
}

/// `cos(theta_2)^2 = 1 - eta^2 (1 - cos(theta_1)^2)` (Snell's law squared); negative on TIR.
/// Evaluated as `(1 - eta^2) + eta^2 cos(theta_1)^2`: at grazing incidence with eta near 1 the
/// written form cancels 1 - (1 - c^2) and loses the c^2 it should return.
template <std::floating_point T>
[[nodiscard]] constexpr T cos2_transmitted(T cos_theta_i, T eta) noexcept {
    const T eta2 = eta * eta;
    return (T(1) - eta2) + eta2 * (cos_theta_i * cos_theta_i);
}

namespace detail {
/// `eta (u + middle cos_theta_i n) - cos_theta_t n`, normalised; nullopt on TIR. middle = +1 is
/// Snell's law, -1 the assignment's photon formula.
template <std::floating_point T>
[[nodiscard]] std::optional<vec3<T>> refract_with_middle_sign(const vec3<T>& u, const vec3<T>& n, T eta,
                                                              T middle) noexcept {
    const T cos_theta_i = std::fmin(T(1), -glm::dot(u, n));
    const T radicand = cos2_transmitted(cos_theta_i, eta);
    if (radicand < T(0)) return std::nullopt; // total internal reflection
    const T cos_theta_t = std::sqrt(radicand);
    return glm::normalize(eta * (u + middle * cos_theta_i * n) - cos_theta_t * n);
}
} // namespace detail

/// Snell's law: `eta (u + cos_theta_i n) - cos_theta_t n` with cos_theta_i = -u.n. The
/// tangential part of u scaled by eta, the normal part set so the result is unit.
template <std::floating_point T>
[[nodiscard]] std::optional<vec3<T>> refract_snell(const vec3<T>& u, const vec3<T>& n, T eta) noexcept {
    return detail::refract_with_middle_sign(u, n, eta, T(1));
}

/// The assignment's photon refraction: the same as Snell's but with the sign of the middle term
/// changed, `eta (u - cos_theta_i n) - cos_theta_t n` = `eta (u + (u.n) n) - cos_theta_t n`, then
/// normalised. The normal part of the result grows by 2 eta cos_theta_i, so photons bend hard
/// toward the normal even when eta = 1. TIR happens exactly where Snell's does.
template <std::floating_point T>
[[nodiscard]] std::optional<vec3<T>> refract_spec(const vec3<T>& u, const vec3<T>& n, T eta) noexcept {
    return detail::refract_with_middle_sign(u, n, eta, T(-1));
}

/// Unpolarised Fresnel reflectance for a dielectric (exact form, pbrt-v4's FrDielectric):
/// cos_theta_i > 0 on the incident side, eta = n1 / n2. Returns 1 on TIR.
template <std::floating_point T>
[[nodiscard]] T fresnel_dielectric(T cos_theta_i, T eta) noexcept {
    const T radicand = cos2_transmitted(cos_theta_i, eta);
    if (radicand < T(0)) return T(1);
    const T cos_theta_t = std::sqrt(radicand);
    // r_parallel and r_perpendicular with eta = n1/n2 (divide both indices by n2).
    const T r_parl = (cos_theta_i - eta * cos_theta_t) / (cos_theta_i + eta * cos_theta_t);
    const T r_perp = (eta * cos_theta_i - cos_theta_t) / (eta * cos_theta_i + cos_theta_t);
    return (r_parl * r_parl + r_perp * r_perp) / T(2);
}

/// Where a ray leaving surface point p (unit geometric normal n) in direction w starts: p pushed
/// along n, to the side w goes, by a margin far above the rounding of p's computation, so that the
/// surface it leaves is not hit again at t ~ 0. The rounding of p is proportional to the larger of
/// |p| and `error_scale`, the magnitude p was computed from (for a sphere |centre| + radius: its
/// hit points near the world origin are tiny but come from large numbers). The margin is 65,536
/// ulps of that (2^-36 relative) in double, 64 ulps in float. `spawn_origin(hit, w)` in
/// scene/hit.hpp passes a hit's own scale.
template <std::floating_point T>
[[nodiscard]] vec3<T> spawn_origin(const vec3<T>& p, const vec3<T>& n, const vec3<T>& w,
                                   T error_scale = T(0)) noexcept {
    constexpr T relative =
        std::numeric_limits<T>::epsilon() * (std::is_same_v<T, float> ? T(64) : T(65536));
    const T scale = std::fmax(std::fmax(max_abs_component(p), error_scale), std::numeric_limits<T>::min());
    return p + std::copysign(relative * scale, glm::dot(w, n)) * n;
}

} // namespace photon
