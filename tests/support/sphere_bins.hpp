#pragma once
/// \file
/// Equal-solid-angle bins on the unit sphere for the direction tests: bands of equal width in
/// the coordinate along an axis (by Archimedes' hat-box theorem, equal widths in that coordinate
/// cut equal areas) times equal azimuth sectors. Expected counts come from the CDF of the
/// distribution along the axis, with the azimuth uniform and independent.
#include <photon/stats/chi_square.hpp>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <vector>

namespace photon::test {

using stats::chi_square_result;
using stats::pearson_chi_square;

/// A (band, sector) histogram of directions about the axis `axis` (unit), with bands over
/// [lo, hi] of the axial coordinate.
class sphere_histogram {
public:
    sphere_histogram(glm::dvec3 axis, int bands, int sectors, double lo = -1.0, double hi = 1.0)
        : axis_(glm::normalize(axis)), bands_(bands), sectors_(sectors), lo_(lo), hi_(hi),
          counts_(static_cast<std::size_t>(bands * sectors), 0.0) {
        // A frame around the axis from a helper axis (not photon::frame: the test should not
        // reuse the code it checks).
        const glm::dvec3 helper = std::fabs(axis_.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        t_ = glm::normalize(helper - glm::dot(helper, axis_) * axis_);
        b_ = glm::cross(axis_, t_);
    }

    /// Adds a unit direction; returns false (and counts it as outside) when its axial coordinate
    /// is outside [lo, hi].
    bool add(const glm::dvec3& w) {
        const double c = glm::dot(w, axis_);
        if (c < lo_ || c > hi_) {
            ++outside_;
            return false;
        }
        const double phi = std::atan2(glm::dot(w, b_), glm::dot(w, t_)) + std::numbers::pi; // [0, 2pi]
        const int band = std::min(bands_ - 1, static_cast<int>((c - lo_) / (hi_ - lo_) * bands_));
        const int sector = std::min(sectors_ - 1, static_cast<int>(phi / (2.0 * std::numbers::pi) * sectors_));
        counts_[static_cast<std::size_t>(band * sectors_ + sector)] += 1.0;
        ++total_;
        return true;
    }

    /// Expected counts when the axial coordinate has CDF `cdf` on [lo, hi] and the azimuth is
    /// uniform: N (F(c1) - F(c0)) / sectors in each cell.
    [[nodiscard]] std::vector<double> expected(const std::function<double(double)>& cdf) const {
        std::vector<double> e(counts_.size());
        const double n = static_cast<double>(total_ + outside_);
        for (int i = 0; i < bands_; ++i) {
            const double c0 = lo_ + (hi_ - lo_) * i / bands_, c1 = lo_ + (hi_ - lo_) * (i + 1) / bands_;
            const double mass = (cdf(c1) - cdf(c0)) / sectors_;
            for (int j = 0; j < sectors_; ++j) e[static_cast<std::size_t>(i * sectors_ + j)] = n * mass;
        }
        return e;
    }

    /// The joint test (every cell).
    [[nodiscard]] chi_square_result joint(const std::function<double(double)>& cdf) const {
        return pearson_chi_square(counts_, expected(cdf));
    }
    /// The axial marginal (bands only).
    [[nodiscard]] chi_square_result axial(const std::function<double(double)>& cdf) const {
        return pearson_chi_square(sum_over(true), sum_expected(cdf, true));
    }
    /// The azimuth marginal (sectors only).
    [[nodiscard]] chi_square_result azimuth(const std::function<double(double)>& cdf) const {
        return pearson_chi_square(sum_over(false), sum_expected(cdf, false));
    }

    [[nodiscard]] std::size_t outside() const noexcept { return outside_; }

private:
    [[nodiscard]] std::vector<double> collapse(const std::vector<double>& cells, bool bands) const {
        std::vector<double> out(static_cast<std::size_t>(bands ? bands_ : sectors_), 0.0);
        for (int i = 0; i < bands_; ++i)
            for (int j = 0; j < sectors_; ++j)
                out[static_cast<std::size_t>(bands ? i : j)] += cells[static_cast<std::size_t>(i * sectors_ + j)];
        return out;
    }
    [[nodiscard]] std::vector<double> sum_over(bool bands) const { return collapse(counts_, bands); }
    [[nodiscard]] std::vector<double> sum_expected(const std::function<double(double)>& cdf, bool bands) const {
        return collapse(expected(cdf), bands);
    }

    glm::dvec3 axis_, t_, b_;
    int bands_, sectors_;
    double lo_, hi_;
    std::vector<double> counts_;
    std::size_t total_ = 0, outside_ = 0;
};

/// CDFs of the axial coordinate.
/// The spec direction's y: the arcsine law, density 1 / (pi sqrt(1 - y^2)) on [-1, 1].
[[nodiscard]] inline double arcsine_cdf(double y) { return 0.5 + std::asin(std::clamp(y, -1.0, 1.0)) / std::numbers::pi; }
/// Uniform on the sphere: the axial coordinate is uniform on [-1, 1].
[[nodiscard]] inline double uniform_sphere_cdf(double z) { return (std::clamp(z, -1.0, 1.0) + 1.0) / 2.0; }
/// Cosine-weighted about the axis: density 2 mu on [0, 1] (cos(theta)/pi per steradian).
[[nodiscard]] inline double cosine_cdf(double mu) { const double m = std::clamp(mu, 0.0, 1.0); return m * m; }
/// Uniform on the hemisphere about the axis: mu uniform on [0, 1].
[[nodiscard]] inline double uniform_hemisphere_cdf(double mu) { return std::clamp(mu, 0.0, 1.0); }

} // namespace photon::test
