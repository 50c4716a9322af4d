#pragma once
/// \file
/// The `traceable_scene` concept: what a photon tracer (or a renderer) needs of a scene:
/// the closest hit of a ray, the material at a hit, the lights.
#include <photon/math/ray.hpp>
#include <photon/scene/material.hpp>

#include <concepts>
#include <cstdint>
#include <optional>
#include <vector>

namespace photon {

/// What the tracer needs of a scene.
template <class S>
concept traceable_scene = requires(const S& s, const ray_t& r, const typename S::hit_type& h) {
    { s.closest_hit(r) } -> std::same_as<std::optional<typename S::hit_type>>;
    { s.material_at(h) } -> std::same_as<const material&>;
    { s.lights() } -> std::same_as<const std::vector<light>&>;
    { s.has_transmissive() } -> std::same_as<bool>;
    { h.point } -> std::convertible_to<dvec3>;
    { h.normal } -> std::convertible_to<dvec3>;
    { h.surface } -> std::convertible_to<std::uint32_t>;
};

} // namespace photon
