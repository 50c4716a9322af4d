#pragma once
/// \file
/// `deposit`: a photon left at a diffuse scattering event (Jensen's photon map record;
/// rendering-notes, "Photon maps"). A path deposits at every diffuse event and goes on, so one
/// emitted photon leaves zero or more deposits. Conventions:
/// - `position` is the hit point, in double (the kd-tree and the estimate work in double);
/// - `direction` is the unit direction the photon travelled in when it arrived (pointing into the
///   surface, the way `photon_t::direction()` points): the direction toward the light it came from
///   is `-direction`;
/// - `normal` is the unit geometric normal of the surface there, as the shape reports it (not
///   flipped toward the photon): the side the photon arrived on is the sign of
///   `-dot(direction, normal)`;
/// - `power` is the RGB power (watts) it carries on arrival, before the surface scatters it;
/// - `bounces` counts the scattering events before this one (0: the light's direct hit);
/// - `specular_path` is true when every earlier event was specular (a mirror or a dielectric
///   event), so the deposit belongs to the caustic map (L S+ D) when `bounces > 0`.
/// Direction, normal and power are stored in float: 72 bytes a deposit instead of 104.
#include <photon/math/vec.hpp>

#include <cstdint>

namespace photon {

/// A photon deposited at a diffuse event.
struct deposit {
    dvec3 position{0.0};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    glm::vec3 power{0.0f};
    std::uint32_t surface = 0xffffffffu; ///< index into the scene's surfaces
    std::uint16_t bounces = 0;           ///< scattering events before this one
    bool specular_path = true;           ///< every earlier event was specular (true at bounce 0)

    /// True when the deposit belongs to the caustic map: light, one or more specular events, here.
    [[nodiscard]] constexpr bool caustic() const noexcept { return bounces > 0 && specular_path; }
    /// True when the photon came straight from the light.
    [[nodiscard]] constexpr bool direct() const noexcept { return bounces == 0; }

    friend constexpr bool operator==(const deposit&, const deposit&) noexcept = default;
};

} // namespace photon
