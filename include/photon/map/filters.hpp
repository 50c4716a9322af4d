#pragma once
/// \file
/// Density-estimation filters for the radiance estimate (rendering-notes, "Photon maps"). A filter
/// is the kernel K(d, r) a photon at distance d from the estimate's point weighs, for the disc of
/// radius r the photons were gathered in, normalised so that its integral over the disc is 1:
///   integral_0^r K(d, r) 2 pi d dd = 1,
/// so the estimate is sum_p f Phi_p K(d_p, r) whatever the filter (the "pi r^2 norm" of Jensen's
/// formula is inside K). Filters take squared distances (d^2, r^2 > 0) and are 0 past r.
#include <cmath>
#include <concepts>
#include <numbers>

namespace photon {

/// A kernel K(d^2, r^2) that integrates to 1 over the disc of radius r.
template <class F>
concept density_filter = requires(const F& f, double distance_squared, double radius_squared) {
    { f.kernel(distance_squared, radius_squared) } -> std::convertible_to<double>;
};

/// The box (constant) filter: K = 1 / (pi r^2) (Jensen 2001: the estimate without a filter).
struct box_filter {
    /// The kernel at squared distance d2 in a disc of squared radius r2.
    [[nodiscard]] double kernel(double d2, double r2) const noexcept {
        return d2 <= r2 ? 1.0 / (std::numbers::pi * r2) : 0.0;
    }
};

/// Jensen's cone filter: w = 1 - d / (k r), normalised by 1 - 2 / (3 k) (Jensen 2001; k >= 1, the
/// larger the flatter). K = w / (pi r^2 (1 - 2 / (3 k))).
struct cone_filter {
    double k = 1.1; ///< Jensen's k_c (>= 1; values below 1 would weigh the rim negative)

    /// The kernel at squared distance d2 in a disc of squared radius r2.
    [[nodiscard]] double kernel(double d2, double r2) const noexcept {
        if (!(d2 <= r2)) return 0.0;
        const double w = 1.0 - std::sqrt(d2 / r2) / k;
        return w / (std::numbers::pi * r2 * (1.0 - 2.0 / (3.0 * k)));
    }
};

/// The Epanechnikov-like biweight filter Mitsuba calls Simpson's: K = 3 / (pi r^2) (1 - d^2/r^2)^2.
struct simpson_filter {
    /// The kernel at squared distance d2 in a disc of squared radius r2.
    [[nodiscard]] double kernel(double d2, double r2) const noexcept {
        if (!(d2 <= r2)) return 0.0;
        const double s = 1.0 - d2 / r2;
        return 3.0 / (std::numbers::pi * r2) * s * s;
    }
};

static_assert(density_filter<box_filter> && density_filter<cone_filter> && density_filter<simpson_filter>);

} // namespace photon
