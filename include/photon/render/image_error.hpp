#pragma once
/// \file
/// `image_error`: how far an image is from a reference on the pixels the reference covers
/// (rendering-notes, "References that check an image"). Conventions: films of the same size, a
/// mask row-major from the top row (film.hpp), 1 = covered; every channel of every covered pixel
/// is one term. RMSE = sqrt(mean (x - y)^2); relMSE = mean (x - y)^2 / (y^2 + 0.01) (the notes'
/// definition, y the reference). A reference of its own standard error s (light_tracer.hpp) adds
/// its variance to the squared difference: E (x - y)^2 = (x - L)^2 + s^2 for an x independent of
/// y, so `noise_corrected_mse` subtracts mean s^2 to estimate the image's own MSE against the
/// truth L (it can come out below 0 when the image is closer than the reference can tell).
#include <photon/render/film.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace photon {

/// An image's error against a reference.
struct image_error {
    double rmse = 0.0;                ///< root mean squared difference
    double rel_mse = 0.0;             ///< mean (x - y)^2 / (y^2 + 0.01)
    double noise_corrected_mse = 0.0; ///< mean (x - y)^2 - mean s^2 (s: the reference's SE)
    std::size_t pixels = 0;           ///< covered pixels compared
};

/// The error of `image` against `reference` on `mask`'s pixels; `reference_error` (the
/// reference's per-pixel standard error) may be empty (then no noise correction).
[[nodiscard]] inline image_error compare_images(const film& image, const film& reference,
                                                const std::vector<std::uint8_t>& mask,
                                                const film& reference_error = {}) {
    if (image.width() != reference.width() || image.height() != reference.height() || mask.size() != image.size())
        throw std::invalid_argument("photon::compare_images: images and mask of different sizes");
    const bool correct = reference_error.size() == image.size();
    double sq = 0.0, rel = 0.0, noise = 0.0;
    std::size_t terms = 0, pixels = 0;
    for (std::size_t p = 0; p < image.size(); ++p) {
        if (!mask[p]) continue;
        ++pixels;
        for (int c = 0; c < 3; ++c) {
            const double x = image.pixels()[p][c], y = reference.pixels()[p][c];
            const double d2 = (x - y) * (x - y);
            sq += d2;
            rel += d2 / (y * y + 0.01);
            if (correct) noise += reference_error.pixels()[p][c] * reference_error.pixels()[p][c];
            ++terms;
        }
    }
    image_error out;
    out.pixels = pixels;
    if (terms == 0) return out;
    out.rmse = std::sqrt(sq / double(terms));
    out.rel_mse = rel / double(terms);
    out.noise_corrected_mse = (sq - noise) / double(terms);
    return out;
}

} // namespace photon
