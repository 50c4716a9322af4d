#pragma once
/// \file
/// Result sets: what a kd-tree walk hands its candidates to (nanoflann's `findNeighbors(result_set)`
/// shape). The tree visits only cells that may hold a point at squared distance <= `bound()`, and
/// calls `add(distance_squared, index)` for every point with `distance_squared <= bound()`; the
/// result set decides what to keep, and may lower its bound as it fills. Distances are squared
/// Euclidean distances in double; indices are the positions of the points in the storage the tree
/// was built over. Every result set here allocates only when it is made (or when `reset` asks for a
/// larger k), never per query, so one per thread serves any number of queries.
#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace photon {

/// What a kd-tree walk hands candidates to.
template <class R>
concept neighbor_result_set = requires(R& r, const R& cr, double distance_squared, std::uint32_t index) {
    { cr.bound() } -> std::convertible_to<double>;
    r.add(distance_squared, index);
};

/// r^2 for a radius r >= 0 (infinity stays infinite); -1, which no squared distance is within, for a
/// negative or NaN radius, so that such a query finds nothing.
[[nodiscard]] constexpr double squared_radius(double r) noexcept { return r >= 0 ? r * r : -1.0; }

/// A point found by a query.
struct neighbor {
    std::uint32_t index = 0;      ///< the point's index in the storage the tree was built over
    double distance_squared = 0;  ///< squared distance to the query point
};

/// The k nearest points within a radius cap: a max-heap of at most k neighbours on the squared
/// distance (Jensen's photon-map search). Until k are held the bound is the cap; then it is the
/// farthest held, and a candidate replaces the farthest only when strictly nearer (a tie with the
/// k-th keeps the one found first: ties make indices ambiguous, never distances).
class knn_result {
public:
    /// Up to k neighbours within `max_radius` (infinite: no cap).
    explicit knn_result(std::size_t k, double max_radius = std::numeric_limits<double>::infinity()) {
        reset(k, max_radius);
    }

    /// Empties the set for a new query (allocates only when k grows past every earlier k).
    void reset(std::size_t k, double max_radius = std::numeric_limits<double>::infinity()) {
        k_ = k;
        cap_squared_ = squared_radius(max_radius);
        heap_.clear();
        heap_.reserve(k);
    }
    /// Empties the set, keeping k and the cap.
    void clear() noexcept { heap_.clear(); }

    /// The squared distance below which a candidate is still wanted (at most the cap squared).
    [[nodiscard]] double bound() const noexcept {
        if (heap_.size() < k_) return cap_squared_;
        return k_ == 0 ? -1.0 : heap_.front().distance_squared; // k = 0 wants nothing
    }
    /// Offers a candidate with `distance_squared <= bound()`.
    void add(double distance_squared, std::uint32_t index) {
        if (heap_.size() < k_) {
            if (!(distance_squared <= cap_squared_)) return;
            heap_.push_back({index, distance_squared});
            std::push_heap(heap_.begin(), heap_.end(), farther);
        } else if (k_ > 0 && distance_squared < heap_.front().distance_squared) {
            std::pop_heap(heap_.begin(), heap_.end(), farther);
            heap_.back() = {index, distance_squared};
            std::push_heap(heap_.begin(), heap_.end(), farther);
        }
    }

    /// How many are held (at most k).
    [[nodiscard]] std::size_t size() const noexcept { return heap_.size(); }
    /// The k asked for.
    [[nodiscard]] std::size_t k() const noexcept { return k_; }
    /// True when k are held.
    [[nodiscard]] bool full() const noexcept { return heap_.size() >= k_; }
    /// The squared cap.
    [[nodiscard]] double cap_squared() const noexcept { return cap_squared_; }
    /// The squared distance of the farthest held (0 when empty).
    [[nodiscard]] double max_distance_squared() const noexcept {
        return heap_.empty() ? 0.0 : heap_.front().distance_squared;
    }
    /// The neighbours held, in heap order (the farthest first); `sort()` orders them nearest first.
    [[nodiscard]] std::span<const neighbor> neighbors() const noexcept { return heap_; }
    /// Orders the neighbours nearest first (the set is then no longer a heap: `clear` before reuse).
    void sort() { std::sort_heap(heap_.begin(), heap_.end(), farther); }

private:
    // The heap's order (a function object, so the heap operations inline it).
    struct nearer_first {
        bool operator()(const neighbor& a, const neighbor& b) const noexcept {
            return a.distance_squared < b.distance_squared;
        }
    };
    static constexpr nearer_first farther{};
    std::size_t k_ = 0;
    double cap_squared_ = 0;
    std::vector<neighbor> heap_;
};

/// Calls `visit(index, distance_squared)` for every point within `radius` (inclusive): a radius
/// query that stores nothing.
template <class Visit>
class radius_visitor {
public:
    /// Visits the points within `radius` of the query.
    radius_visitor(double radius, Visit visit) : bound_(squared_radius(radius)), visit_(std::forward<Visit>(visit)) {}
    /// The squared radius.
    [[nodiscard]] double bound() const noexcept { return bound_; }
    /// Hands a candidate to the visitor.
    void add(double distance_squared, std::uint32_t index) { visit_(index, distance_squared); }

private:
    double bound_;
    Visit visit_;
};

/// Forwards to another result set only the candidates `accept(index)` keeps (e.g. photons on the
/// side of the surface a radiance estimate looks from), so a k-nearest search finds the k nearest
/// accepted points rather than k points some of which are then dropped.
template <neighbor_result_set Result, class Accept>
class accepting {
public:
    /// Filters the candidates offered to `result`.
    accepting(Result& result, Accept accept) : result_(&result), accept_(std::forward<Accept>(accept)) {}
    /// The inner set's bound.
    [[nodiscard]] double bound() const noexcept { return result_->bound(); }
    /// Offers the candidate to the inner set when accepted.
    void add(double distance_squared, std::uint32_t index) {
        if (accept_(index)) result_->add(distance_squared, index);
    }

private:
    Result* result_;
    Accept accept_;
};

static_assert(neighbor_result_set<knn_result>);

} // namespace photon
