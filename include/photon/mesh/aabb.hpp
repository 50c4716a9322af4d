#pragma once
/// \file
/// Axis-aligned boxes and the conservative ray-box slab test the BVH traverses with.
#include <photon/math/ray.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>

namespace photon {

/// An axis-aligned box; the default one is empty (lo = +inf, hi = -inf) and grows by `extend`.
template <std::floating_point T>
struct aabb {
    vec3<T> lo{std::numeric_limits<T>::infinity()};
    vec3<T> hi{-std::numeric_limits<T>::infinity()};

    /// Grows the box to hold p.
    constexpr void extend(const vec3<T>& p) noexcept {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    /// Grows the box to hold b.
    constexpr void extend(const aabb& b) noexcept {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    /// True when the box holds no point.
    [[nodiscard]] constexpr bool empty() const noexcept {
        return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z);
    }
    /// hi - lo (meaningless for an empty box).
    [[nodiscard]] constexpr vec3<T> extent() const noexcept { return hi - lo; }
    /// Surface area, 0 for an empty box (the SAH's measure).
    [[nodiscard]] constexpr T area() const noexcept {
        if (empty()) return T(0);
        const vec3<T> e = extent();
        return T(2) * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
    /// The axis (0, 1, 2) along which the box is longest.
    [[nodiscard]] constexpr int longest_axis() const noexcept {
        const vec3<T> e = extent();
        return e.x >= e.y ? (e.x >= e.z ? 0 : 2) : (e.y >= e.z ? 1 : 2);
    }
};

/// A ray prepared for box tests: origin and componentwise 1 / direction (infinite for a zero
/// component).
template <std::floating_point T>
struct box_ray {
    vec3<T> origin;
    vec3<T> inverse_direction;

    explicit box_ray(const basic_ray<T>& ray) noexcept
        : origin(ray.origin()), inverse_direction(T(1) / ray.direction()) {}
};

/// The entry parameter of the ray into box b within [t_min, t_max], or +inf when it misses.
/// Conservative: the far distance is widened by 1 + 2 gamma(3) (Ize, "Robust BVH Ray Traversal",
/// JCGT 2(2), 2013), so rounding never culls a box the ray touches, which would break the
/// watertightness of the triangle test. A 0 * inf = NaN (the origin on a slab plane of a ray
/// parallel to it) compares false and leaves the interval as it was: also conservative.
template <std::floating_point T>
[[nodiscard]] constexpr T enter_box(const box_ray<T>& r, const aabb<T>& b, T t_min,
                                    T t_max) noexcept {
    constexpr T eps = std::numeric_limits<T>::epsilon() / 2; // unit roundoff
    constexpr T widen = T(1) + T(2) * (T(3) * eps / (T(1) - T(3) * eps));
    T t_near = t_min;
    T t_far = t_max;
    for (int i = 0; i < 3; ++i) {
        T t0 = (b.lo[i] - r.origin[i]) * r.inverse_direction[i];
        T t1 = (b.hi[i] - r.origin[i]) * r.inverse_direction[i];
        if (t0 > t1) std::swap(t0, t1);
        t1 += std::fabs(t1) * (widen - T(1));
        if (t0 > t_near) t_near = t0;
        if (t1 < t_far) t_far = t1;
    }
    return t_near <= t_far ? t_near : std::numeric_limits<T>::infinity();
}

} // namespace photon
