#pragma once
/// \file
/// The `direction_sampler` concept: a policy that draws emission directions and diffuse-bounce
/// directions from a `uniform_random_source`. Directions are unit vectors pointing away from
/// the point; `diffuse(rng, normal, incoming)` gets the incident direction as the photon travels.
#include <photon/math/vec.hpp>

#include <concepts>

namespace photon {

/// A direction-sampling policy.
template <class D, class Rng>
concept direction_sampler = requires(const D& d, Rng& rng, const dvec3& v) {
    { d.emit(rng) } -> std::same_as<dvec3>;
    { d.diffuse(rng, v, v) } -> std::same_as<dvec3>;
};

} // namespace photon
