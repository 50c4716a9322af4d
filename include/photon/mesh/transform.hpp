#pragma once
/// \file
/// The placement of a mesh block: `scale S`, then `rotate X Y Z DEGREES` (right-handed, about
/// the axis through the origin), then `translate X Y Z`.
#include <photon/math/vec.hpp>

#include <cmath>
#include <numbers>

namespace photon {

/// Uniform scale, rotation about an axis, translation, applied in that order.
struct mesh_transform {
    double scale = 1.0;
    dvec3 rotate_axis{0.0, 1.0, 0.0}; ///< any non-zero length; ignored when the angle is 0
    double rotate_degrees = 0.0;
    dvec3 translate{0.0};

    /// Where the point p of the file goes in the scene.
    [[nodiscard]] dvec3 operator()(const dvec3& p) const noexcept {
        dvec3 q = scale * p;
        if (rotate_degrees != 0.0) {
            // Rodrigues' rotation formula: q cos + (k x q) sin + k (k . q)(1 - cos).
            const dvec3 k = glm::normalize(rotate_axis);
            const double angle = rotate_degrees * std::numbers::pi / 180.0;
            const double c = std::cos(angle), s = std::sin(angle);
            q = q * c + glm::cross(k, q) * s + k * (glm::dot(k, q) * (1.0 - c));
        }
        return q + translate;
    }

    /// True when the transform mirrors space (a negative scale), which turns faces inside out.
    [[nodiscard]] bool mirrors() const noexcept { return scale < 0.0; }
};

} // namespace photon
