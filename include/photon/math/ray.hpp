#pragma once
/// \file
/// `ray_t`: an origin and a direction. The assignment derives `photon_t` from it, so its data
/// members are protected, not private.
#include <photon/math/vec.hpp>

namespace photon {

/// A ray `origin + t * direction`, t >= 0. The direction is stored as given (callers normalise).
template <std::floating_point T>
class basic_ray {
public:
    using scalar = T;
    using vector = vec3<T>;

    constexpr basic_ray() noexcept = default;
    constexpr basic_ray(const vector& origin, const vector& direction) noexcept
        : origin_(origin), direction_(direction) {}

    /// Where the ray starts.
    [[nodiscard]] constexpr const vector& origin() const noexcept { return origin_; }
    /// Which way it goes.
    [[nodiscard]] constexpr const vector& direction() const noexcept { return direction_; }
    /// The point at parameter t.
    [[nodiscard]] constexpr vector at(T t) const noexcept { return origin_ + t * direction_; }

    /// Move the ray: new origin and direction.
    constexpr void reset(const vector& origin, const vector& direction) noexcept {
        origin_ = origin;
        direction_ = direction;
    }

    friend constexpr bool operator==(const basic_ray&, const basic_ray&) noexcept = default;

protected:
    vector origin_{T(0)};
    vector direction_{T(0), T(0), T(-1)};
};

/// The assignment's ray type, in double precision.
using ray_t = basic_ray<double>;

} // namespace photon
