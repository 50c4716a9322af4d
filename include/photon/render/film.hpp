#pragma once
/// \file
/// `film`: a W x H image of linear RGB radiance (W sr^-1 m^-2 per channel; rendering-notes, "Units,
/// lights, camera"), before any tone mapping. Conventions:
/// - pixels are stored row-major in the order of a written image: `at(column, row)` with row 0 the
///   TOP row. The camera's pixel (i, j) (j counts up from the bottom row, scene/camera.hpp) is
///   column i, row H-1-j: `at_camera(i, j)`;
/// - determinism: a film's bits never depend on thread count or scheduling. Either each pixel is
///   written by exactly one job (render/pixel_loop.hpp: one keyed stream a pixel), or several
///   partial films (light tracing's splats, one film per block of photons) are summed by `merge`
///   in a fixed order (block order), never as they finish.
#include <photon/math/vec.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace photon {

/// A W x H film of linear RGB radiance.
class film {
public:
    /// The empty 0 x 0 film.
    film() = default;
    /// A black film of width x height (both >= 0).
    film(int width, int height)
        : width_(width < 0 ? 0 : width), height_(height < 0 ? 0 : height),
          pixels_(std::size_t(width_) * std::size_t(height_), dvec3(0.0)) {}

    /// Columns.
    [[nodiscard]] int width() const noexcept { return width_; }
    /// Rows.
    [[nodiscard]] int height() const noexcept { return height_; }
    /// Pixels (width x height).
    [[nodiscard]] std::size_t size() const noexcept { return pixels_.size(); }

    /// The pixel at (column, row), row 0 on top.
    [[nodiscard]] dvec3& at(int column, int row) noexcept { return pixels_[index(column, row)]; }
    /// The pixel at (column, row), row 0 on top.
    [[nodiscard]] const dvec3& at(int column, int row) const noexcept { return pixels_[index(column, row)]; }
    /// The pixel of the camera's (i, j) (j up from the bottom row): column i, row H-1-j.
    [[nodiscard]] dvec3& at_camera(int i, int j) noexcept { return at(i, height_ - 1 - j); }
    /// The pixel of the camera's (i, j) (j up from the bottom row): column i, row H-1-j.
    [[nodiscard]] const dvec3& at_camera(int i, int j) const noexcept { return at(i, height_ - 1 - j); }

    /// Row-major index of (column, row).
    [[nodiscard]] std::size_t index(int column, int row) const noexcept {
        return std::size_t(row) * std::size_t(width_) + std::size_t(column);
    }
    /// All pixels, row-major from the top row.
    [[nodiscard]] const std::vector<dvec3>& pixels() const noexcept { return pixels_; }
    /// All pixels, row-major from the top row.
    [[nodiscard]] std::vector<dvec3>& pixels() noexcept { return pixels_; }

    /// Adds `value` to pixel (column, row) (a splat; ignored outside the film).
    void add(int column, int row, const dvec3& value) noexcept {
        if (column < 0 || row < 0 || column >= width_ || row >= height_) return;
        pixels_[index(column, row)] += value;
    }

    /// Adds another film of the same size pixel by pixel. Call it in a fixed order (block order)
    /// so that the sum's rounding, hence its bits, does not depend on scheduling.
    void merge(const film& other) {
        if (other.width_ != width_ || other.height_ != height_)
            throw std::invalid_argument("photon::film::merge: films of different sizes");
        for (std::size_t p = 0; p < pixels_.size(); ++p) pixels_[p] += other.pixels_[p];
    }

    /// Multiplies every pixel by s (e.g. 1 / samples).
    void scale(double s) noexcept {
        for (dvec3& p : pixels_) p *= s;
    }

    /// The mean of every pixel (0 for an empty film).
    [[nodiscard]] dvec3 mean() const noexcept {
        dvec3 sum(0.0);
        for (const dvec3& p : pixels_) sum += p;
        return pixels_.empty() ? sum : sum / double(pixels_.size());
    }

    friend bool operator==(const film&, const film&) = default;

private:
    int width_ = 0;
    int height_ = 0;
    std::vector<dvec3> pixels_;
};

} // namespace photon
