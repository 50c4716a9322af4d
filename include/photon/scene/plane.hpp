#pragma once
/// \file
/// Infinite planes `dot(normal, x - point) = 0`. The normal is unit (normalised when built) and is
/// returned as the hit normal from both sides; a ray parallel to the plane misses it.
#include <photon/scene/hit.hpp>

#include <cmath>
#include <optional>

namespace photon {

/// A plane of scalar type T.
template <std::floating_point T>
struct basic_plane {
    using scalar = T;

    vec3<T> normal{T(0), T(1), T(0)}; ///< unit
    vec3<T> point{T(0)};

    /// A plane through `point` with normal direction `normal` (any non-zero length).
    [[nodiscard]] static basic_plane through(const vec3<T>& point, const vec3<T>& normal) noexcept {
        return basic_plane{glm::normalize(normal), point};
    }

    /// The hit with t_min < t < t_max, if any.
    [[nodiscard]] std::optional<surface_hit<T>> intersect(const basic_ray<T>& ray, T t_min,
                                                          T t_max) const noexcept {
        const T denominator = glm::dot(normal, ray.direction());
        if (denominator == T(0)) return std::nullopt; // parallel: no single hit
        const T t = glm::dot(normal, point - ray.origin()) / denominator;
        if (!(t > t_min) || !(t < t_max)) return std::nullopt;
        vec3<T> p = ray.at(t);
        p -= glm::dot(normal, p - point) * normal; // back onto the plane: removes the rounding of o + t d
        return surface_hit<T>{t, p, normal};
    }
};

/// The tracer's plane, in double precision.
using plane = basic_plane<double>;

} // namespace photon
