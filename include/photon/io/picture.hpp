#pragma once
/// \file
/// Pictures of photons as the scene's camera sees them: each photon is projected through the eye
/// onto the image plane (camera.hpp) and drawn as a point, the pixel's colour the mean colour of
/// its photons and its brightness growing with the log of their number, so both a dense caustic
/// and a sparse wall stay visible. The raster is 8-bit RGB, row 0 on top; writing it as PNG is
/// the program's business (the examples use stb_image_write).
#include <photon/scene/camera.hpp>
#include <photon/scene/material.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace photon {

/// An 8-bit RGB image, rows top to bottom.
struct raster {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb; ///< width * height * 3 bytes
};

/// Accumulates photons into pixels.
class photon_picture {
public:
    explicit photon_picture(const camera& view)
        : view_(view), sum_(std::size_t(view.width) * std::size_t(view.height), dvec3(0.0)),
          count_(std::size_t(view.width) * std::size_t(view.height), 0) {}

    /// Adds a point of colour `colour` (components in [0, 1]); points outside the picture or behind
    /// the eye are skipped. Returns whether it landed in the picture.
    bool add(const dvec3& point, const dvec3& colour) {
        const auto at = view_.project(point);
        if (!at) return false;
        const double column = std::round(at->column), row = std::round(at->row);
        if (!(column >= 0.0 && column < view_.width && row >= 0.0 && row < view_.height)) return false;
        const std::size_t index = std::size_t(row) * std::size_t(view_.width) + std::size_t(column);
        sum_[index] += colour;
        ++count_[index];
        return true;
    }

    /// Adds every photon of a range (objects with `position()`), coloured by `colour_of(photon)`.
    template <class Photons, class ColourOf>
    std::size_t add_all(const Photons& photons, ColourOf&& colour_of) {
        std::size_t landed = 0;
        for (const auto& p : photons) landed += add(dvec3(p.position()), colour_of(p)) ? 1 : 0;
        return landed;
    }

    /// The picture: black where no photon landed.
    [[nodiscard]] raster render() const {
        raster out{view_.width, view_.height, std::vector<std::uint8_t>(sum_.size() * 3, 0)};
        const std::uint32_t most = count_.empty() ? 0 : *std::max_element(count_.begin(), count_.end());
        const double scale = most > 0 ? 1.0 / std::log1p(double(most)) : 0.0;
        for (std::size_t i = 0; i < sum_.size(); ++i) {
            if (count_[i] == 0) continue;
            const double brightness = 0.35 + 0.65 * std::log1p(double(count_[i])) * scale;
            const dvec3 c = sum_[i] / double(count_[i]) * brightness;
            for (int k = 0; k < 3; ++k)
                out.rgb[3 * i + std::size_t(k)] =
                    static_cast<std::uint8_t>(std::clamp(c[k], 0.0, 1.0) * 255.0 + 0.5);
        }
        return out;
    }

private:
    camera view_;
    std::vector<dvec3> sum_;
    std::vector<std::uint32_t> count_;
};

/// A display colour for a material: its ambient colour scaled to a maximum of 1 (the scene's own
/// colour), else its diffuse, else light gray.
[[nodiscard]] inline dvec3 display_colour(const material& m) {
    for (const dvec3& c : {m.ambient, m.diffuse, m.specular}) {
        const double top = std::max({c.x, c.y, c.z});
        if (top > 0.0) return glm::max(c / top, dvec3(0.0));
    }
    return dvec3(0.8);
}

} // namespace photon
