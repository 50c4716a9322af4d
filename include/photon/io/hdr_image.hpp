#pragma once
/// \file
/// Linear HDR images in memory, and their files: PFM (Portable Float Map, no dependency) and the
/// tone-mapped 8-bit picture a PNG shows. Conventions:
/// - `hdr_image` holds linear RGB (W sr^-1 m^-2 per channel for a rendered film) row-major, row 0
///   the TOP row (render/film.hpp's order);
/// - `pfm_bytes`: the colour PFM ("PF", little-endian: scale -1), whose rows run bottom to top, as
///   the format says (Paul Debevec's HDRShop definition);
/// - `tone_map`: value x 2^stops, then the sRGB transfer function (IEC 61966-2-1: 12.92 x below
///   0.0031308, else 1.055 x^(1/2.4) - 0.055), clamped to [0, 1], rounded to 8 bits. No other
///   curve: a pixel brighter than 1 after the exposure saturates.
#include <photon/io/picture.hpp>
#include <photon/math/vec.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace photon {

/// A linear RGB image, row 0 on top.
struct hdr_image {
    int width = 0;            ///< columns
    int height = 0;           ///< rows
    std::vector<dvec3> rgb{}; ///< width * height pixels, row-major from the top row
};

/// The image as a colour PFM file (little-endian floats, rows bottom to top).
[[nodiscard]] inline std::string pfm_bytes(const hdr_image& image) {
    std::string out = "PF\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n-1.0\n";
    const std::size_t header = out.size();
    out.resize(header + std::size_t(image.width) * std::size_t(image.height) * 12);
    char* at = out.data() + header;
    for (int row = image.height - 1; row >= 0; --row)
        for (int column = 0; column < image.width; ++column) {
            const dvec3& p = image.rgb[std::size_t(row) * std::size_t(image.width) + std::size_t(column)];
            for (int c = 0; c < 3; ++c) {
                std::uint32_t bits = std::bit_cast<std::uint32_t>(static_cast<float>(p[c]));
                if constexpr (std::endian::native == std::endian::big)
                    bits = (bits >> 24) | ((bits >> 8) & 0xff00u) | ((bits << 8) & 0xff0000u) | (bits << 24);
                std::memcpy(at, &bits, 4);
                at += 4;
            }
        }
    return out;
}

/// The sRGB transfer function of a linear value in [0, 1].
[[nodiscard]] inline double srgb_encode(double x) noexcept {
    x = std::clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

/// The 8-bit sRGB picture of `image` after scaling it by 2^stops (see the file comment).
[[nodiscard]] inline raster tone_map(const hdr_image& image, double stops) {
    raster out{image.width, image.height, std::vector<std::uint8_t>(image.rgb.size() * 3)};
    const double scale = std::exp2(stops);
    for (std::size_t p = 0; p < image.rgb.size(); ++p)
        for (int c = 0; c < 3; ++c) {
            const double v = image.rgb[p][c] * scale;
            out.rgb[3 * p + std::size_t(c)] =
                static_cast<std::uint8_t>(std::lround(srgb_encode(std::isfinite(v) ? v : 0.0) * 255.0));
        }
    return out;
}

/// The exposure (stops) that maps the image's mean luminance over its non-black pixels to 0.18
/// (middle gray); 0 for a black image. Luminance: Rec. 709 weights 0.2126, 0.7152, 0.0722.
[[nodiscard]] inline double auto_exposure(const hdr_image& image) {
    double sum = 0.0;
    std::size_t lit = 0;
    for (const dvec3& p : image.rgb) {
        const double y = 0.2126 * p.x + 0.7152 * p.y + 0.0722 * p.z;
        if (y > 0.0 && std::isfinite(y)) {
            sum += y;
            ++lit;
        }
    }
    if (lit == 0 || !(sum > 0.0)) return 0.0;
    return std::log2(0.18 / (sum / double(lit)));
}

} // namespace photon
