#pragma once
/// \file
/// The radiance estimate from a photon map (Jensen 2001; rendering-notes, "Photon maps"):
///   L(x, w_o) = sum_p f(w_p, w_o) Phi_p K(d_p, r),
/// over the k nearest deposits p within `max_radius` of x that arrived on the side of the surface
/// w_o leaves from, K the filter's kernel (filters.hpp: it holds the disc area pi r^2 and the
/// filter's normalisation), and the irradiance estimate E(x) = sum_p Phi_p K(d_p, r) (no f).
/// Conventions (pbrt's):
/// - `w_o` is the unit direction from x toward the viewer (away from the surface);
/// - w_p, the direction handed to f as w_i, is -deposit::direction: from x toward where the photon
///   came from (away from the surface);
/// - f is any callable f(w_i, w_o) -> dvec3 (the BSDF's value, 1/sr), e.g. Lambert's rho / pi;
/// - a deposit is on w_o's side when -dot(direction, normal) and dot(w_o, normal) have the same
///   sign (its own normal: photons of a thin wall's other face are never used);
/// - r: the distance of the k-th (farthest) deposit used when k were found within `max_radius`.
///   When fewer were (a handful, or none), r = `max_radius`: the deposits found are all those in
///   that disc, so their power over its area is the consistent estimate, and none gives 0. With
///   no cap (infinite `max_radius`) and fewer than k in the whole map, r is the farthest found.
///   An estimate whose r would be 0 (every deposit used exactly at x, no cap) is 0: the estimate
///   never returns NaN or infinity for finite deposits.
/// A `radiance_estimator` holds its k-nearest buffer: it allocates when made, never per estimate;
/// make one per thread (the map itself is shared, read-only).
#include <photon/core/deposit.hpp>
#include <photon/map/filters.hpp>
#include <photon/map/photon_map.hpp>
#include <photon/map/result_set.hpp>
#include <photon/math/vec.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <type_traits>

namespace photon {

/// A BSDF value f(w_i, w_o) -> RGB (both directions unit, pointing away from the surface).
template <class F>
concept bsdf_value = std::invocable<const F&, const dvec3&, const dvec3&> &&
                     std::convertible_to<std::invoke_result_t<const F&, const dvec3&, const dvec3&>, dvec3>;

/// How many deposits an estimate gathers, and how far.
struct estimate_options {
    std::size_t k = 100;                                          ///< deposits to gather
    double max_radius = std::numeric_limits<double>::infinity(); ///< the radius cap r_max
};

/// Radiance and irradiance estimates with one filter; one per thread.
template <class Filter = box_filter>
class radiance_estimator {
    static_assert(density_filter<Filter>, "photon::radiance_estimator: Filter must satisfy photon::density_filter");

public:
    /// An estimator gathering `options.k` deposits, weighting them with `filter`.
    explicit radiance_estimator(estimate_options options = {}, Filter filter = {})
        : options_(options), filter_(filter), found_(options.k, options.max_radius) {}

    /// The irradiance (W m^-2 per channel) at x on the side `side` points to (any vector off the
    /// surface on that side, e.g. the normal turned toward the viewer).
    [[nodiscard]] dvec3 irradiance(const photon_map& map, const dvec3& x, const dvec3& side) {
        return estimate(map, x, side, [](const deposit& d) { return dvec3(d.power); });
    }

    /// The radiance (W sr^-1 m^-2 per channel) leaving x toward w_o, reflected by f.
    template <class Bsdf>
    [[nodiscard]] dvec3 radiance(const photon_map& map, const dvec3& x, const dvec3& w_o, const Bsdf& f) {
        static_assert(bsdf_value<Bsdf>, "photon::radiance_estimator::radiance: f must satisfy photon::bsdf_value");
        return estimate(map, x, w_o, [&](const deposit& d) {
            const dvec3 w_i = -dvec3(d.direction);
            return dvec3(f(w_i, w_o)) * dvec3(d.power);
        });
    }

    /// The radius r the last estimate divided by (0 when it found nothing).
    [[nodiscard]] double last_radius() const noexcept { return std::sqrt(last_radius_squared_); }
    /// The deposits the last estimate used.
    [[nodiscard]] std::size_t last_count() const noexcept { return found_.size(); }
    /// The options.
    [[nodiscard]] const estimate_options& options() const noexcept { return options_; }

private:
    template <class Weight>
    dvec3 estimate(const photon_map& map, const dvec3& x, const dvec3& side, const Weight& weight) {
        last_radius_squared_ = 0;
        found_.reset(options_.k, options_.max_radius);
        const std::vector<deposit>& deposits = map.deposits();
        accepting same_side(found_, [&](std::uint32_t i) {
            const deposit& d = deposits[i];
            const dvec3 n(d.normal);
            return -glm::dot(dvec3(d.direction), n) * glm::dot(side, n) > 0.0;
        });
        map.tree().find_neighbors(x, same_side);
        if (found_.size() == 0) return dvec3(0.0);
        const bool capped = std::isfinite(found_.cap_squared());
        double r2 = found_.full() || !capped ? found_.max_distance_squared() : found_.cap_squared();
        if (!(r2 > 0.0)) {
            if (!capped) return dvec3(0.0); // every deposit used sits at x: no disc to spread over
            r2 = found_.cap_squared();
            if (!(r2 > 0.0)) return dvec3(0.0);
        }
        last_radius_squared_ = r2;
        dvec3 sum(0.0);
        for (const neighbor& n : found_.neighbors())
            sum += weight(deposits[n.index]) * filter_.kernel(n.distance_squared, r2);
        return sum;
    }

    estimate_options options_;
    Filter filter_;
    knn_result found_;
    double last_radius_squared_ = 0;
};

} // namespace photon
