#pragma once
/// \file
/// `kd_tree`: a static 3-d tree over points, built once, answering k-nearest (with a radius cap)
/// and radius queries through a result set (result_set.hpp). Conventions:
/// - the tree copies each point's position (double) and index into its own array, in leaf order,
///   when it is built; it does not keep a reference to the storage, which may then change or go;
///   a query reports indices into that storage as it was;
/// - points with a NaN or infinite coordinate are left out (never found);
/// - distances are Euclidean, handed to result sets squared;
/// - queries are `const` and touch nothing but the result set, so any number of threads may query
///   one tree at once, each with its own result set.
/// The tree is a sliding-midpoint tree with leaf buckets (Maneewongvatana and Mount 1999; the
/// split nanoflann uses): a cell is cut across the longest side of its points' bounding box at its
/// middle, and a cut that leaves fewer than 1/8 of the points on one side becomes a median cut, so
/// the depth stays O(log n) on any input. Cells of at most `leaf_size` points, or whose points all
/// coincide, are leaves. A query descends to the near child first and visits the far one only when
/// the distance from the query to that cell, kept incrementally per axis (Arya and Mount 1993),
/// is within the result set's bound. bench/map_bench.cpp measures it against Jensen's
/// heap-ordered balanced tree and nanoflann (docs/performance.md, "Photon maps").
#include <photon/map/positions.hpp>
#include <photon/map/result_set.hpp>
#include <photon/math/vec.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace photon {

/// Build settings of a `kd_tree`.
struct kd_tree_options {
    std::uint32_t leaf_size = 32; ///< most points in a leaf (at least 1); 32 measured fastest here
};

/// A static kd-tree over 3-d points.
class kd_tree {
public:
    /// A point as the tree stores it: its position and its index in the storage it came from.
    struct entry {
        dvec3 position;      ///< where the point is
        std::uint32_t index; ///< its index in the storage the tree was built over
    };

    /// The empty tree (every query finds nothing).
    kd_tree() = default;

    /// Builds over points 0..n-1 read through `position(i)`. Throws std::length_error past 2^31 - 1
    /// points.
    template <position_accessor Position>
    kd_tree(std::size_t n, const Position& position, kd_tree_options options = {}) {
        if (n > max_points) throw std::length_error("photon::kd_tree: more than 2^31 - 1 points");
        entries_.reserve(n);
        for (std::size_t i = 0; i < n; ++i) {
            const dvec3 p = position(i);
            if (is_finite(p)) entries_.push_back({p, static_cast<std::uint32_t>(i)});
        }
        build(std::max<std::uint32_t>(options.leaf_size, 1));
    }

    /// Builds over a storage of deposits, photons or points (positions.hpp).
    template <positioned_storage Storage>
    explicit kd_tree(const Storage& storage, kd_tree_options options = {})
        : kd_tree(static_cast<std::size_t>(storage.size()), positions_of(storage), options) {}

    /// Points in the tree.
    [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }
    /// True when the tree holds no point.
    [[nodiscard]] bool empty() const noexcept { return entries_.empty(); }
    /// Bytes the tree holds (points and nodes), without the object itself.
    [[nodiscard]] std::size_t memory_bytes() const noexcept {
        return entries_.capacity() * sizeof(entry) + nodes_.capacity() * sizeof(node);
    }
    /// The points in leaf order (each with its index).
    [[nodiscard]] const std::vector<entry>& entries() const noexcept { return entries_; }

    /// Hands every point whose squared distance to `query` is at most `result.bound()` (as it is
    /// when the point is reached) to `result.add`.
    template <class Result>
    void find_neighbors(const dvec3& query, Result& result) const {
        static_assert(neighbor_result_set<Result>,
                      "photon::kd_tree::find_neighbors: Result must satisfy photon::neighbor_result_set");
        if (nodes_.empty()) return;
        std::array<double, 3> offset{}; // squared distance from the query to the cell, per axis
        double distance_squared = 0;
        for (int a = 0; a < 3; ++a) {
            const double below = lower_[a] - query[a], above = query[a] - upper_[a];
            const double d = below > 0 ? below : above > 0 ? above : 0.0;
            offset[static_cast<std::size_t>(a)] = d * d;
            distance_squared += d * d;
        }
        if (distance_squared <= result.bound()) search(0, query, result, distance_squared, offset);
    }

    /// The k nearest points within `max_radius` into `result` (reset first).
    void nearest(const dvec3& query, std::size_t k, double max_radius, knn_result& result) const {
        result.reset(k, max_radius);
        find_neighbors(query, result);
    }

    /// Calls visit(index, distance_squared) for every point within `radius` (inclusive).
    template <class Visit>
    void for_each_within(const dvec3& query, double radius, Visit&& visit) const {
        radius_visitor<Visit&> v(radius, visit);
        find_neighbors(query, v);
    }

private:
    static constexpr std::size_t max_points = 0x7fffffffu;
    static constexpr std::uint32_t leaf_flag = 0x80000000u;

    // Inner node: its left child follows it; `right` is the right child; every point of the left
    // child has coordinate <= low along `axis`, every point of the right one >= high (low <= high).
    // Leaf: points [begin, end & ~leaf_flag) of entries_.
    struct node {
        double low, high;
        std::uint32_t right_or_begin, axis_or_end;
    };

    template <class Result>
    void search(std::uint32_t at, const dvec3& q, Result& result, double distance_squared,
                std::array<double, 3>& offset) const {
        const node& n = nodes_[at];
        if (n.axis_or_end & leaf_flag) {
            const std::uint32_t end = n.axis_or_end & ~leaf_flag;
            for (std::uint32_t i = n.right_or_begin; i < end; ++i) {
                const dvec3 d = entries_[i].position - q;
                const double d2 = d.x * d.x + d.y * d.y + d.z * d.z;
                if (d2 <= result.bound()) result.add(d2, entries_[i].index);
            }
            return;
        }
        const std::uint32_t axis = n.axis_or_end;
        const double to_low = q[static_cast<int>(axis)] - n.low, to_high = q[static_cast<int>(axis)] - n.high;
        std::uint32_t near_child = at + 1, far_child = n.right_or_begin;
        double cut = to_high * to_high; // the query is on the low side: the far cell starts at high
        if (to_low + to_high >= 0) {
            std::swap(near_child, far_child);
            cut = to_low * to_low;
        }
        search(near_child, q, result, distance_squared, offset);
        // The far cell's distance: this axis's term becomes the distance to the cut (Arya-Mount).
        const double old = offset[axis];
        const double far_distance_squared = distance_squared - old + cut;
        if (far_distance_squared <= result.bound()) {
            offset[axis] = cut;
            search(far_child, q, result, far_distance_squared, offset);
            offset[axis] = old;
        }
    }

    void build(std::uint32_t leaf_size) {
        if (entries_.empty()) return;
        nodes_.reserve(2 * (entries_.size() / leaf_size) + 1);
        const auto [lo, hi] = bounds(0, static_cast<std::uint32_t>(entries_.size()));
        lower_ = lo;
        upper_ = hi;
        divide(0, static_cast<std::uint32_t>(entries_.size()), leaf_size);
        nodes_.shrink_to_fit();
    }

    [[nodiscard]] std::pair<dvec3, dvec3> bounds(std::uint32_t begin, std::uint32_t end) const noexcept {
        dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
        for (std::uint32_t i = begin; i < end; ++i) {
            lo = glm::min(lo, entries_[i].position);
            hi = glm::max(hi, entries_[i].position);
        }
        return {lo, hi};
    }

    std::uint32_t divide(std::uint32_t begin, std::uint32_t end, std::uint32_t leaf_size) {
        const auto at = static_cast<std::uint32_t>(nodes_.size());
        nodes_.push_back({0.0, 0.0, begin, end | leaf_flag});
        const std::uint32_t count = end - begin;
        if (count <= leaf_size) return at;
        const auto [lo, hi] = bounds(begin, end);
        const dvec3 extent = hi - lo;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
        if (!(extent[axis] > 0)) return at; // every point coincides: no cut separates them
        const auto first = entries_.begin() + begin, last = entries_.begin() + end;
        const double middle = lo[axis] + 0.5 * extent[axis];
        auto cut = std::partition(first, last, [&](const entry& e) { return e.position[axis] < middle; });
        const auto left = static_cast<std::uint32_t>(cut - first);
        if (left < count / 8 || count - left < count / 8 || left == 0 || left == count) {
            // Too uneven (or the midpoint rounded onto an end): cut at the median instead.
            cut = first + count / 2;
            std::nth_element(first, cut, last, [&](const entry& a, const entry& b) {
                return a.position[axis] < b.position[axis];
            });
        }
        const auto mid = static_cast<std::uint32_t>(cut - entries_.begin());
        double low = -std::numeric_limits<double>::infinity(), high = std::numeric_limits<double>::infinity();
        for (std::uint32_t i = begin; i < mid; ++i) low = std::max(low, entries_[i].position[axis]);
        for (std::uint32_t i = mid; i < end; ++i) high = std::min(high, entries_[i].position[axis]);
        divide(begin, mid, leaf_size);
        const std::uint32_t right = divide(mid, end, leaf_size);
        nodes_[at] = {low, high, right, static_cast<std::uint32_t>(axis)};
        return at;
    }

    std::vector<entry> entries_;
    std::vector<node> nodes_;
    dvec3 lower_{0.0}, upper_{0.0}; // the bounding box of every point
};

} // namespace photon
