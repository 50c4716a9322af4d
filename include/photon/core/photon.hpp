#pragma once
/// \file
/// `photon_t`: a ray that carries power. A stored photon's origin is where it stuck, its
/// direction the one it arrived with. Besides the power (the assignment's one extra member),
/// it records the index of the surface it stuck to, which statistics and pictures use.
/// `operator<<` writes `x y z dx dy dz r g b surface` with the shortest decimal that reads back to
/// the same double; `operator>>` reads it back bit for bit.
#include <photon/detail/number_format.hpp>
#include <photon/math/ray.hpp>

#include <cstdint>
#include <istream>
#include <ostream>

namespace photon {

/// A photon in scalar type T.
template <std::floating_point T>
class basic_photon : public basic_ray<T> {
public:
    using typename basic_ray<T>::vector;
    /// Surface index of a photon that has not stuck anywhere.
    static constexpr std::uint32_t no_surface = 0xffffffffu;
    /// The assignment's initial power.
    static constexpr T spec_power = T(100);

    /// A photon at the origin going -z with the spec power.
    constexpr basic_photon() noexcept = default;
    /// A photon leaving `position` in `direction` with `power` (the spec's (100, 100, 100) by default).
    constexpr basic_photon(const vector& position, const vector& direction,
                           const vector& power = vector(spec_power)) noexcept
        : basic_ray<T>(position, direction), power_(power) {}

    /// Where it is (after `stick`: where it stuck).
    [[nodiscard]] constexpr const vector& position() const noexcept { return this->origin_; }
    /// Its RGB power.
    [[nodiscard]] constexpr const vector& power() const noexcept { return power_; }
    /// The surface it stuck to, or `no_surface`.
    [[nodiscard]] constexpr std::uint32_t surface() const noexcept { return surface_; }

    /// Sets the power.
    constexpr void set_power(const vector& power) noexcept { power_ = power; }
    /// Sticks the photon at `point` on `surface`, keeping its incoming direction.
    constexpr void stick(const vector& point, std::uint32_t surface) noexcept {
        this->origin_ = point;
        surface_ = surface;
    }

    friend constexpr bool operator==(const basic_photon&, const basic_photon&) noexcept = default;

    friend std::ostream& operator<<(std::ostream& out, const basic_photon& p) {
        detail::char_buffer buffer;
        const vector* parts[] = {&p.origin_, &p.direction_, &p.power_};
        for (const vector* v : parts)
            for (int k = 0; k < 3; ++k) buffer.number((*v)[k]).put(' ');
        buffer.number(p.surface_);
        return out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    }

    friend std::istream& operator>>(std::istream& in, basic_photon& p) {
        basic_photon read;
        vector* parts[] = {&read.origin_, &read.direction_, &read.power_};
        for (vector* v : parts)
            for (int k = 0; k < 3; ++k)
                if (!detail::read_number(in, (*v)[k])) return in;
        if (!detail::read_number(in, read.surface_)) return in;
        p = read;
        return in;
    }

private:
    vector power_{spec_power};
    std::uint32_t surface_ = no_surface;
};

/// The assignment's photon type, in double precision.
using photon_t = basic_photon<double>;

} // namespace photon
