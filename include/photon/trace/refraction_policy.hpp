#pragma once
/// \file
/// The `refraction_policy` concept. `transmit(u, normal, ior)`: `u` is the unit incident
/// direction (the way it travels), `normal` the unit geometric outward normal, `ior` the
/// material's index (its inside). The photon enters when dot(u, normal) < 0 and leaves otherwise.
/// Returns the new unit direction, or `std::nullopt` on total internal reflection.
#include <photon/math/vec.hpp>

#include <concepts>
#include <optional>

namespace photon {

/// A refraction convention.
template <class R>
concept refraction_policy = requires(const R& r, const dvec3& v, double ior) {
    { r.transmit(v, v, ior) } -> std::same_as<std::optional<dvec3>>;
};

} // namespace photon
