#pragma once
/// \file
/// What an intersection reports. Geometry never throws: `intersect` returns
/// `std::optional<surface_hit<T>>`, empty on a miss.
#include <photon/math/optics.hpp>
#include <photon/math/ray.hpp>

#include <concepts>
#include <cstdint>
#include <optional>

namespace photon {

/// A hit on one shape: ray parameter, point, and unit geometric normal (outward for closed
/// shapes, the plane's own normal for planes: it does not flip toward the ray).
template <std::floating_point T>
struct surface_hit {
    T t;
    vec3<T> point;
    vec3<T> normal;
    /// The magnitude the rounding of `point` is proportional to, when it exceeds |point| (0: use
    /// |point|). A sphere sets |centre| + radius; `spawn_origin` sizes its margin from it.
    T error_scale = T(0);
};

/// A hit in a scene: the shape's hit plus which surface (object) of the scene it is on.
template <std::floating_point T>
struct scene_hit : surface_hit<T> {
    std::uint32_t surface; ///< index into `scene::surfaces()`
};

/// Where a ray leaving the surface of hit h in direction w starts (see `spawn_origin` in
/// math/optics.hpp): off the surface by a margin above the rounding of h's point.
template <std::floating_point T>
[[nodiscard]] vec3<T> spawn_origin(const surface_hit<T>& h, const vec3<T>& w) noexcept {
    return spawn_origin(h.point, h.normal, w, h.error_scale);
}

} // namespace photon
