#pragma once
/// \file
/// Spheres. Two intersection algorithms, chosen by a tag type:
/// - `naive_quadratic`: the textbook `(-b -+ sqrt(b^2 - 4ac)) / 2a`; loses digits when the ray
///   passes far from the centre relative to the radius, or nearly grazes it;
/// - `robust_quadratic` (the default): the discriminant from the squared distance between the
///   centre and the line (Haines et al., Ray Tracing Gems ch. 7, as pbrt-v4 does), the smaller root
///   through `c / q` to avoid cancellation, and the hit point re-projected onto the sphere.
/// The normal is the unit outward normal at the hit, whichever side the ray comes from.
#include <photon/scene/hit.hpp>

#include <cmath>
#include <optional>

namespace photon {

/// Tag: the textbook quadratic.
struct naive_quadratic {};
/// Tag: the cancellation-free quadratic with a re-projected hit point (the default).
struct robust_quadratic {};

/// A sphere of scalar type T, intersected with Algorithm.
template <std::floating_point T, class Algorithm = robust_quadratic>
struct basic_sphere {
    using scalar = T;
    using algorithm = Algorithm;

    vec3<T> center{T(0)};
    T radius = T(1);

    /// The nearest hit with t_min < t < t_max, if any.
    [[nodiscard]] std::optional<surface_hit<T>> intersect(const basic_ray<T>& ray, T t_min,
                                                          T t_max) const noexcept {
        if (const auto t = hit_distance(ray, t_min, t_max)) return hit_at(ray, *t);
        return std::nullopt;
    }

    /// The t of the nearest hit with t_min < t < t_max, if any: the cheap half of `intersect`,
    /// which the scene's closest-hit loop runs on every sphere.
    [[nodiscard]] std::optional<T> hit_distance(const basic_ray<T>& ray, T t_min, T t_max) const noexcept {
        const vec3<T> f = ray.origin() - center;
        const vec3<T>& d = ray.direction();
        const T a = glm::dot(d, d);
        const T b_half = glm::dot(f, d);
        const T c = glm::dot(f, f) - radius * radius;
        T t0, t1;
        if constexpr (std::is_same_v<Algorithm, naive_quadratic>) {
            const T b = T(2) * b_half;
            const T discriminant = b * b - T(4) * a * c;
            if (!(discriminant >= T(0))) return std::nullopt;
            const T root = std::sqrt(discriminant);
            t0 = (-b - root) / (T(2) * a);
            t1 = (-b + root) / (T(2) * a);
        } else {
            // l: from the centre to the point of the line closest to it; disc = a (r^2 - |l|^2)
            // equals b^2/4 - ac but without its cancellation (RTG ch. 7, eq. 10).
            const vec3<T> l = f - (b_half / a) * d;
            const T discriminant = a * (radius * radius - glm::dot(l, l));
            if (!(discriminant >= T(0))) return std::nullopt;
            const T q = -(b_half + std::copysign(std::sqrt(discriminant), b_half));
            t0 = c / q;
            t1 = q / a;
            if (t0 > t1) std::swap(t0, t1);
            if (q == T(0)) t0 = t1 = T(0); // ray starts on the surface, tangent to it
        }
        T t = t0;
        if (!(t > t_min)) t = t1;
        if (!(t > t_min) || !(t < t_max)) return std::nullopt;
        return t;
    }

    /// The hit at a t that `hit_distance` returned: point, outward normal, error scale.
    [[nodiscard]] surface_hit<T> hit_at(const basic_ray<T>& ray, T t) const noexcept {
        vec3<T> p = ray.at(t);
        vec3<T> n = p - center;
        const T length = glm::length(n);
        // p == centre only when the radius is below the centre's rounding: face the ray.
        n = length > T(0) ? n / length : -glm::normalize(ray.direction());
        if constexpr (!std::is_same_v<Algorithm, naive_quadratic>) p = center + radius * n;
        // p = o + t d (naive) or c + r n (robust): rounded relative to |c| + r, not to |p|.
        return surface_hit<T>{t, p, n, max_abs_component(center) + radius};
    }
};

/// The tracer's sphere: double precision, robust quadratic.
using sphere = basic_sphere<double>;

} // namespace photon
