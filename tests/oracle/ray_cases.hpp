#pragma once
/// \file
/// Ray generators for the exact oracle: rays built in double, then rounded to the scalar type
/// under test. The rounded values are the problem the oracle solves exactly, so the rounding of
/// the generation is never counted as an error of the routine.
#include <photon/math/vec.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace photon::oracle {

/// One sphere problem in scalar type T.
template <class T>
struct sphere_problem {
    vec3<T> origin, direction, center;
    T radius;
};

/// One plane problem: the plane is `dot(normal, x) = distance` with the stored (rounded) values.
template <class T>
struct plane_problem {
    vec3<T> origin, direction, normal;
    T distance;
};

/// How the sphere rays are aimed.
enum class sphere_kind {
    generic, ///< aim points uniform over a disk of radius 2r about the centre, across the ray
    tangent, ///< passing the centre at r + delta, |delta| <= 256 eps (|f| + r): at the limit
    far_small_tangent, ///< the same, with the origin 1000 radii away (the naive formula's bane)
};

inline constexpr double tangent_spread = 256; ///< M: tangent offsets within M eps (|f| + r)

struct generator {
    std::mt19937_64 gen;
    std::uniform_real_distribution<double> uni{-1.0, 1.0};

    explicit generator(std::uint64_t seed) : gen(seed) {}
    double u() { return uni(gen); }
    dvec3 unit() {
        for (;;) {
            const dvec3 v{u(), u(), u()};
            const double l = glm::length(v);
            if (l > 0.1 && l <= 1.0) return v / l;
        }
    }
    /// Two unit vectors perpendicular to w and to each other.
    std::pair<dvec3, dvec3> across(const dvec3& w) {
        const dvec3 a = glm::normalize(glm::cross(w, unit()));
        return {a, glm::cross(w, a)};
    }

    template <class T>
    sphere_problem<T> sphere(sphere_kind kind) {
        const double eps = std::numeric_limits<T>::epsilon();
        const double radius = kind == sphere_kind::far_small_tangent ? 1e-2 : std::exp2(u()); // 0.5 .. 2
        const dvec3 center = 10.0 * dvec3{u(), u(), u()};
        const double distance = kind == sphere_kind::far_small_tangent ? 1000 * radius : radius * (6 + 4 * u()); // 2r..10r
        const dvec3 origin = center + distance * unit();
        const dvec3 toward = glm::normalize(center - origin);
        const auto [a, b] = across(toward);
        dvec3 aim;
        if (kind == sphere_kind::generic) {
            double x, y;
            do { x = u(), y = u(); } while (x * x + y * y > 1);
            aim = center + 2 * radius * (x * a + y * b);
        } else {
            const double delta = u() * tangent_spread * eps * (distance + radius);
            // The point at distance r + delta from the centre, across the ray: a line through
            // origin and aim passes the centre at ~(r + delta) (the aim is at the closest point
            // only to first order; the oracle measures the exact miss distance anyway).
            const double d = radius + delta;
            const double along = std::sqrt(distance * distance - d * d);
            const double angle = std::atan2(d, along);
            aim = origin + std::cos(angle) * toward + std::sin(angle) * a;
        }
        sphere_problem<T> p;
        p.origin = vec3<T>(origin);
        p.center = vec3<T>(center);
        p.radius = T(radius);
        p.direction = glm::normalize(vec3<T>(glm::normalize(aim - origin)));
        return p;
    }

    /// generic: normals, origins and directions at random (|origin| <= 10 * sqrt 3);
    /// nearly parallel: |normal . direction| = 2^k eps with k uniform in [-10, 20], either sign.
    template <class T>
    plane_problem<T> plane(bool nearly_parallel) {
        const double eps = std::numeric_limits<T>::epsilon();
        plane_problem<T> p;
        p.normal = glm::normalize(vec3<T>(unit()));
        const dvec3 point = 10.0 * dvec3{u(), u(), u()};
        p.distance = glm::dot(p.normal, vec3<T>(point)); // as basic_plane::through stores it
        const dvec3 origin = 10.0 * dvec3{u(), u(), u()};
        dvec3 dir = unit();
        if (nearly_parallel) {
            const dvec3 n(p.normal);
            const dvec3 along = glm::normalize(dir - glm::dot(dir, n) * n);
            const double slope = std::exp2(15 * u() + 5) * eps * (u() < 0 ? -1 : 1);
            dir = glm::normalize(along + slope * n);
        }
        p.origin = vec3<T>(origin);
        p.direction = glm::normalize(vec3<T>(dir));
        return p;
    }
};

} // namespace photon::oracle
