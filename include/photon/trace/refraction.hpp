#pragma once
/// \file
/// Refraction policies: what happens to a caustic photon at a transmissive surface.
/// `transmit(u, normal, ior)`: `u` is the unit incident direction (the way it travels), `normal`
/// the unit geometric outward normal, `ior` the material's index (its inside). The photon enters
/// when dot(u, normal) < 0 and leaves otherwise. Returns the new unit direction, or
/// `std::nullopt` on total internal reflection (the tracer then mirrors the photon).
#include <photon/math/optics.hpp>
#include <photon/trace/refraction_policy.hpp>

#include <concepts>
#include <optional>

namespace photon {

/// The course's fixed index of the medium outside every object (n1).
inline constexpr double course_outside_index = 1.000293;

/// Spec: the assignment's sign-changed photon refraction (`refract_spec`). Entering: about N with
/// eta = n1 / ior. Leaving: about -N with eta = n1 * ior, because the course passes 1 / ior as n2
/// when a ray leaves; a quirk, reproduced.
struct spec_refraction {
    double n_outside = course_outside_index;

    [[nodiscard]] std::optional<dvec3> transmit(const dvec3& u, const dvec3& normal, double ior) const noexcept {
        if (glm::dot(u, normal) < 0.0) return refract_spec(u, normal, n_outside / ior);
        return refract_spec(u, -normal, n_outside * ior);
    }
};

/// Physical: Snell's law with the relative index (n_outside / ior entering, ior / n_outside
/// leaving); n_outside is 1 (vacuum) unless set.
struct snell_refraction {
    double n_outside = 1.0;

    [[nodiscard]] std::optional<dvec3> transmit(const dvec3& u, const dvec3& normal, double ior) const noexcept {
        if (glm::dot(u, normal) < 0.0) return refract_snell(u, normal, n_outside / ior);
        return refract_snell(u, -normal, ior / n_outside);
    }
};

static_assert(refraction_policy<spec_refraction>);
static_assert(refraction_policy<snell_refraction>);

} // namespace photon
