#pragma once
/// \file
/// Vector vocabulary over GLM. Every direction in photon is a unit vector pointing the way light
/// travels unless a name says otherwise; normals returned by shapes are unit and geometric
/// (outward for spheres, along the scene file's `normal` for planes).
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <concepts>

namespace photon {

/// A 3-vector of scalar type T (GLM's storage and operators).
template <std::floating_point T>
using vec3 = glm::vec<3, T, glm::defaultp>;
/// The double-precision 3-vector the tracer works in.
using dvec3 = glm::dvec3;

/// True when every component of v is finite (no NaN, no infinity).
template <std::floating_point T>
[[nodiscard]] constexpr bool is_finite(const vec3<T>& v) noexcept {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// The largest absolute component of v.
template <std::floating_point T>
[[nodiscard]] constexpr T max_abs_component(const vec3<T>& v) noexcept {
    return std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
}

/// Mean of the three components (the spec's Kd and Ks from an RGB triple).
template <std::floating_point T>
[[nodiscard]] constexpr T mean(const vec3<T>& v) noexcept {
    return (v.x + v.y + v.z) / T(3);
}

} // namespace photon
