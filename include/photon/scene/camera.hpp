#pragma once
/// \file
/// The course camera: the image plane is z = 0, pixel (i, j) is the world point
/// (i/(W-1)*WW, j/(H-1)*WH, 0), the eye is at `viewpoint`, and row j = H-1 is the top row of a
/// written image. Unset values default to the airball camera (640x480 over 8x6, eye at (4,3,6)).
/// Camera rays (rendering-notes, "Units, lights, camera"): a pinhole at `viewpoint`; the ray of
/// film position (i, j) (pixel units, j up from the bottom row) goes from the eye through
/// `pixel_point(i, j)`; pixel (i, j) covers i +- 1/2, j +- 1/2, so `pixel_ray(i, j, u, v)` with
/// (u, v) uniform in [0, 1)^2 samples its square. A ray's direction is a unit vector away from the eye.
#include <photon/math/ray.hpp>
#include <photon/math/vec.hpp>

#include <optional>
#include <string>

namespace photon {

/// Where a world point lands in the picture: column and row of the written image (row 0 on top),
/// as real numbers; round them to pick a pixel.
struct image_point {
    double column;
    double row;
};

/// The scene's camera.
struct camera {
    std::string name;
    int width = 640;           ///< pixeldim W
    int height = 480;          ///< pixeldim H
    double world_width = 8.0;  ///< worlddim WW
    double world_height = 6.0; ///< worlddim WH
    dvec3 viewpoint{4.0, 3.0, 6.0};

    /// The world point of pixel (i, j) on the image plane (j counts up from the bottom row).
    [[nodiscard]] dvec3 pixel_point(double i, double j) const noexcept {
        return {i / (width - 1) * world_width, j / (height - 1) * world_height, 0.0};
    }

    /// The ray from the eye through film position (i, j) (pixel units; need not be whole).
    [[nodiscard]] ray_t ray_through(double i, double j) const noexcept {
        return ray_t(viewpoint, glm::normalize(pixel_point(i, j) - viewpoint));
    }

    /// The ray through pixel (i, j) at (u, v) in [0, 1)^2 of its square: (0.5, 0.5) is its centre.
    [[nodiscard]] ray_t pixel_ray(int i, int j, double u, double v) const noexcept {
        return ray_through(i + (u - 0.5), j + (v - 0.5));
    }

    /// Projects p through the eye onto the image plane. Empty when p is not in front of the eye
    /// (the eye looks toward -z) or the projection is not finite. The result may lie outside the
    /// picture; callers clip.
    [[nodiscard]] std::optional<image_point> project(const dvec3& p) const noexcept {
        const double depth = viewpoint.z - p.z; // > 0: in front of the eye
        if (!(depth > 0.0)) return std::nullopt;
        // The line eye -> p meets z = 0 at eye + s (p - eye), s = eye.z / depth.
        const double s = viewpoint.z / depth;
        const double x = viewpoint.x + s * (p.x - viewpoint.x);
        const double y = viewpoint.y + s * (p.y - viewpoint.y);
        const double i = x / world_width * (width - 1);
        const double j = y / world_height * (height - 1);
        if (!std::isfinite(i) || !std::isfinite(j)) return std::nullopt;
        return image_point{i, (height - 1) - j};
    }
};

} // namespace photon
