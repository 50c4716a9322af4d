#pragma once
/// \file
/// `hash_grid`: a uniform grid over points that each carry a search radius (SPPM's visible
/// points), hashed into a table (Teschner et al. 2003's hash of the integer cell coordinates, as
/// pbrt-v4's SPPM uses). Conventions:
/// - an item i with centre c_i and radius r_i is listed in every cell its box c_i +- r_i overlaps,
///   so a query point x finds every item with |x - c_i| < r_i in the one bucket of x's cell (and
///   others that share the bucket: callers test the distance);
/// - items are inserted in index order, so a bucket lists them in increasing index order and a
///   query's visiting order is fixed: it does not depend on threads;
/// - the cell size is the largest radius (so an item covers at most 2 x 2 x 2 cells).
#include <photon/math/vec.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace photon {

/// A hashed uniform grid of items with radii (see the file comment).
class hash_grid {
public:
    /// An empty grid.
    hash_grid() = default;

    /// The grid over items with centres `centres[i]` and radii `radii[i]`; an item with a
    /// non-positive or non-finite radius, or a non-finite centre, is left out.
    hash_grid(std::span<const dvec3> centres, std::span<const double> radii) {
        const std::size_t n = std::min(centres.size(), radii.size());
        double largest = 0.0;
        bool any = false;
        for (std::size_t i = 0; i < n; ++i) {
            if (!valid(centres[i], radii[i])) continue;
            largest = std::max(largest, radii[i]);
            if (!any) lo_ = hi_ = centres[i];
            lo_ = glm::min(lo_, centres[i]);
            hi_ = glm::max(hi_, centres[i]);
            any = true;
        }
        if (!any) return;
        cell_ = largest;
        buckets_.assign(std::max<std::size_t>(n, 1), {});
        for (std::size_t i = 0; i < n; ++i) {
            if (!valid(centres[i], radii[i])) continue;
            const auto a = cell_of(centres[i] - dvec3(radii[i]));
            const auto b = cell_of(centres[i] + dvec3(radii[i]));
            for (std::int64_t z = a[2]; z <= b[2]; ++z)
                for (std::int64_t y = a[1]; y <= b[1]; ++y)
                    for (std::int64_t x = a[0]; x <= b[0]; ++x) {
                        auto& bucket = buckets_[hash(x, y, z)];
                        // A bucket may already hold i (two of its cells hash alike): once is enough.
                        if (bucket.empty() || bucket.back() != i) bucket.push_back(std::uint32_t(i));
                    }
        }
    }

    /// The items that may cover x (a superset, in increasing index order); empty when x is not finite.
    [[nodiscard]] std::span<const std::uint32_t> candidates(const dvec3& x) const noexcept {
        if (buckets_.empty() || !is_finite(x)) return {};
        const auto c = cell_of(x);
        return buckets_[hash(c[0], c[1], c[2])];
    }

    /// The cell size (the largest radius; 0 when empty).
    [[nodiscard]] double cell_size() const noexcept { return cell_; }

private:
    [[nodiscard]] static bool valid(const dvec3& c, double r) noexcept {
        return is_finite(c) && std::isfinite(r) && r > 0.0;
    }

    [[nodiscard]] std::array<std::int64_t, 3> cell_of(const dvec3& x) const noexcept {
        // Clamped a cell beyond the items' bounds: a far point maps to an edge cell, never overflows.
        const dvec3 q = glm::clamp(x, lo_ - dvec3(2 * cell_), hi_ + dvec3(2 * cell_));
        const dvec3 g = glm::floor((q - lo_) / cell_);
        return {std::int64_t(g.x), std::int64_t(g.y), std::int64_t(g.z)};
    }

    [[nodiscard]] std::size_t hash(std::int64_t x, std::int64_t y, std::int64_t z) const noexcept {
        const std::uint64_t h = (std::uint64_t(x) * 73856093u) ^ (std::uint64_t(y) * 19349663u) ^
                                (std::uint64_t(z) * 83492791u);
        return std::size_t(h % buckets_.size());
    }

    dvec3 lo_{0.0}, hi_{0.0};
    double cell_ = 0.0;
    std::vector<std::vector<std::uint32_t>> buckets_;
};

} // namespace photon
