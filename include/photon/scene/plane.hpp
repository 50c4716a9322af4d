#pragma once
/// \file
/// Infinite planes `dot(normal, x - point) = 0`. The normal is unit (normalised when built) and is
/// returned as the hit normal from both sides; a ray parallel to the plane misses it.
#include <photon/scene/hit.hpp>

#include <cmath>
#include <optional>

namespace photon {

/// A plane of scalar type T, stored as `dot(normal, x) = distance` with a unit normal. Keeping the
/// offset instead of a point makes the rounding of a hit test scale with the hit's own coordinates,
/// not with those of the point the scene file happened to give.
template <std::floating_point T>
struct basic_plane {
    using scalar = T;

    vec3<T> normal{T(0), T(1), T(0)}; ///< unit
    T distance = T(0);                ///< dot(normal, x) for every x on the plane

    /// The plane through `point` with normal direction `normal` (any non-zero length).
    [[nodiscard]] static basic_plane through(const vec3<T>& point, const vec3<T>& normal) noexcept {
        const vec3<T> n = glm::normalize(normal);
        return basic_plane{n, glm::dot(n, point)};
    }

    /// The hit with t_min < t < t_max, if any.
    [[nodiscard]] std::optional<surface_hit<T>> intersect(const basic_ray<T>& ray, T t_min,
                                                          T t_max) const noexcept {
        if (const auto t = hit_distance(ray, t_min, t_max)) return hit_at(ray, *t);
        return std::nullopt;
    }

    /// The t of the hit with t_min < t < t_max, if any (the cheap half of `intersect`).
    [[nodiscard]] std::optional<T> hit_distance(const basic_ray<T>& ray, T t_min, T t_max) const noexcept {
        const T denominator = glm::dot(normal, ray.direction());
        if (denominator == T(0)) return std::nullopt; // parallel: no single hit
        const T t = (distance - glm::dot(normal, ray.origin())) / denominator;
        if (!(t > t_min) || !(t < t_max)) return std::nullopt;
        return t;
    }

    /// The hit at a t that `hit_distance` returned.
    [[nodiscard]] surface_hit<T> hit_at(const basic_ray<T>& ray, T t) const noexcept {
        vec3<T> p = ray.at(t);
        p -= (glm::dot(normal, p) - distance) * normal; // back onto the plane: undoes o + t d's rounding
        return surface_hit<T>{t, p, normal, T(0)}; // p's rounding is relative to |p| (|distance| <= |p|)
    }
};

/// The tracer's plane, in double precision.
using plane = basic_plane<double>;

} // namespace photon
