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
/// - the cell size is twice the largest radius, so an item's box (side 2 r <= one cell) meets at
///   most 2 x 2 x 2 cells (3 a side where rounding puts an end just past a cell boundary): on
///   mirror-caustic 320 x 240 an item is listed in 6-8 cells, against 12-22 with a cell of the
///   largest radius; a query then tests 34-37 candidates instead of 25-28, which did not show in
///   the photon pass's processor time (docs/performance.md, "SPPM on threads");
/// - the buckets are compressed rows (offsets into one array of item indices), built on threads
///   by a two-pass counting sort (per-range counts, a prefix sum, a scatter) into arrays that a
///   rebuild (`build`, once an SPPM iteration) reuses without allocating;
/// - `covering(x, visit)` makes the exact test itself, on the grid's own copy of each item's
///   centre and squared radius (32 bytes an item, built in the bounds pass), so that a query reads
///   its candidates' balls from one dense array instead of from the caller's records; with the
///   visible points' splat data in a line of their own (sppm_events.hpp, `splat_point`), SPPM's
///   photon stage took 7 % less time on one thread, and its 2-thread run less extra processor
///   time (docs/performance.md, "The splat's reads");
/// - processes that share memory can build one grid together (`build_shared` over a `grid_team`):
///   the same counting sort with a part a process, its arrays in the team's regions, so that the
///   ranks of one machine build an SPPM iteration's grid once instead of once each (at 640 x 480 the
///   2-rank render stage took 0.91-0.95 of the time; at 160 x 120 no change, since the grid's lines
///   then come from the other core's cache: docs/performance.md, "The grid built once a machine").
#include <photon/core/parallel.hpp>
#include <photon/math/vec.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace photon {

/// The processes that build one `hash_grid` together, in memory they share (ranks of one machine:
/// photon/mpi/shared_team.hpp; threads in a test). Every process calls the members in the same
/// order with the same arguments.
class grid_team {
public:
    /// The regions a team holds: 0-2 the grid's (`hash_grid::build_shared`), 3-5 its items'
    /// (`sppm_renderer::trace_camera(share, team)`: the visible points, written by their owners).
    static constexpr std::size_t regions = 6;

    virtual ~grid_team() = default;
    /// This process, 0 .. ranks() - 1.
    [[nodiscard]] virtual unsigned rank() const noexcept = 0;
    /// The processes.
    [[nodiscard]] virtual unsigned ranks() const noexcept = 0;
    /// Shared region k (0 .. regions - 1) of at least `bytes` bytes, at an address this process can
    /// use (its own mapping), aligned to 64 bytes (a cache line; every process's mapping at the same
    /// offset from it). While it is large enough its bytes are kept and
    /// nothing is exchanged; growing it (every process alike, since all ask the same) is
    /// collective, and the grown region is new memory: its old bytes are lost, its old address
    /// invalid. Throws on every process when one failed, or could not allocate.
    [[nodiscard]] virtual std::byte* region(std::size_t k, std::size_t bytes) = 0;
    /// Collective: a barrier after which every process sees what every process wrote to the
    /// regions before it. When some process passes a `failure` (not empty: what went wrong),
    /// every process throws, with the first failed process's message.
    virtual void sync(std::string_view failure) = 0;
    // A team's regions hold one grid and its items: the last ones made through it (a second
    // renderer sharing the same team overwrites the first's arrays).
};

/// A hashed uniform grid of items with radii (see the file comment).
class hash_grid {
public:
    /// An empty grid.
    hash_grid() = default;

    /// The grid over items with centres `centres[i]` and radii `radii[i]`, built on `threads`
    /// threads (0: all; the grid is the same for any count); an item with a non-positive or
    /// non-finite radius, or a non-finite centre, is left out.
    hash_grid(std::span<const dvec3> centres, std::span<const double> radii, unsigned threads = 1) {
        build(centres, radii, threads);
    }

    /// Rebuilds the grid over new items (as the constructor), reusing the memory of the last build:
    /// an SPPM iteration's grid allocates nothing once the first one has grown the arrays.
    void build(std::span<const dvec3> centres, std::span<const double> radii, unsigned threads = 1) {
        const std::size_t n = std::min(centres.size(), radii.size());
        lo_ = hi_ = qlo_ = qhi_ = dvec3(0.0);
        cell_ = per_cell_ = 0.0;
        bits_ = 0;
        if (n >= std::numeric_limits<std::uint32_t>::max()) throw std::length_error("photon::hash_grid: 2^32 items or more");
        const std::size_t parts = std::min<std::size_t>(threads == 0 ? hardware_threads() : std::max(1u, threads),
                                                        std::max<std::size_t>(n / 4096, 1));
        shared_ = false;
        if (!bound(centres, radii, n, parts)) {
            offsets_.clear(); // no buckets: every query is empty
            items_.clear();
            return;
        }
        // A power of two >= n buckets, indexed by the top bits of a multiplicative hash (no division).
        while ((std::size_t(1) << bits_) < n) ++bits_;
        const std::size_t buckets = std::size_t(1) << bits_;
        // A counting sort in two passes over T contiguous ranges of items. Pass 1: range t hashes
        // its items once, counts them per bucket (counts_[t * buckets + b]) and lists each (bucket,
        // item) entry in cells_[t * T + u], u being the owner of the bucket: the buckets are cut
        // into T contiguous blocks, owner(b) = b T / 2^bits. Then every (bucket, range) gets a
        // start, in bucket order, range order, and in pass 2 owner u writes the entries of its
        // buckets, range by range in item order, reading them back instead of hashing again. So a
        // bucket lists its items in increasing index order, whatever T, and each thread writes
        // only its own block of items_: cut by item ranges instead, both threads' writes landed in
        // the same cache lines (a bucket's range-0 and range-1 entries are neighbours), and the
        // 2-thread build took as long as the 1-thread one (docs/performance.md, "SPPM on threads").
        counts_.resize(parts * buckets);
        if (cells_.size() < parts * parts) cells_.resize(parts * parts);
        each_part(parts, [&](std::size_t t) {
            std::uint32_t* count = counts_.data() + t * buckets;
            std::fill(count, count + buckets, 0u);
            hash_items(centres, radii, n * t / parts, n * (t + 1) / parts, parts, count, cells_.data() + t * parts, nullptr);
        });
        std::size_t total = 0;
        for (std::size_t k = 0; k < parts * parts; ++k) total += cells_[k].entries.size();
        if (total >= std::numeric_limits<std::uint32_t>::max())
            throw std::length_error("photon::hash_grid: 2^32 (item, cell) entries or more");
        offsets_.resize(buckets + 1);
        prefix(parts, buckets);
        items_.resize(total);
        each_part(parts, [&](std::size_t u) {
            for (std::size_t t = 0; t < parts; ++t) {
                std::uint32_t* next = counts_.data() + t * buckets;
                for (const entry& e : cells_[t * parts + u].entries) items_[next[e.bucket]++] = e.item;
            }
        });
    }

    /// Calls visit(i) for each item i that covers x, |x - c_i| < r_i, in increasing index order
    /// (none when x is not finite). The test is dot(c_i - x, c_i - x) < r_i r_i in double, exactly
    /// what a caller testing `candidates(x)` itself would compute.
    template <class Visit>
    void covering(const dvec3& x, Visit&& visit) const {
        const ball* const balls = shared_ ? balls_view_ : balls_.data();
        for (const std::uint32_t i : candidates(x)) {
            const ball& b = balls[i];
            const dvec3 d = b.centre - x;
            if (glm::dot(d, d) < b.r2) visit(i);
        }
    }

    /// The items that may cover x (a superset, in increasing index order); empty when x is not finite.
    [[nodiscard]] std::span<const std::uint32_t> candidates(const dvec3& x) const noexcept {
        const std::uint32_t* const offsets = shared_ ? offsets_view_ : (offsets_.empty() ? nullptr : offsets_.data());
        if (offsets == nullptr || !is_finite(x)) return {};
        const auto c = cell_of(x);
        const std::size_t h = hash(c[0], c[1], c[2]);
        return {(shared_ ? items_view_ : items_.data()) + offsets[h], offsets[h + 1] - offsets[h]};
    }

    /// Builds the grid over the items (as `build`) together with the other processes of `team`,
    /// in the team's shared regions: every process passes the same items (each its own copy) and
    /// the same `bounds` (team.ranks() + 1 increasing indices from 0 to the item count), and
    /// process r hashes the items [bounds[r], bounds[r + 1]) and lists the items of its block of
    /// buckets (the counting sort of `build` with a part a process), so each process does 1 / R
    /// of the work and all of them query one grid. The buckets list the same items in the same
    /// order as `build`'s: `covering` visits the same items. Collective (two `sync`s, and a third in
    /// a build whose entries outgrow the last one's room); the grid reads the team's regions until
    /// the next build. A process that fails makes every process throw, at the same sync (the
    /// team's exception, with its message).
    void build_shared(std::span<const dvec3> centres, std::span<const double> radii, std::span<const std::size_t> bounds,
                      grid_team& team) {
        const std::size_t n = std::min(centres.size(), radii.size());
        const std::size_t parts = team.ranks(), t = team.rank();
        // The same checks on every process (the same arguments): all throw, or none.
        if (parts == 0 || t >= parts || bounds.size() != parts + 1 || bounds.front() != 0 || bounds.back() != n ||
            !std::is_sorted(bounds.begin(), bounds.end()))
            throw std::invalid_argument("photon::hash_grid::build_shared: bounds must be 0 <= ... <= n, one a process + 1");
        if (n >= std::numeric_limits<std::uint32_t>::max()) throw std::length_error("photon::hash_grid: 2^32 items or more");
        lo_ = hi_ = qlo_ = qhi_ = dvec3(0.0);
        cell_ = per_cell_ = 0.0;
        bits_ = 0;
        shared_ = true;
        offsets_view_ = nullptr, items_view_ = nullptr, balls_view_ = nullptr;
        // Every process finds the bounds over all the items itself (min and max are exact: the
        // same on all), so that each hashes its own items at once.
        if (!bound<false>(centres, radii, n, 1)) return; // no valid item, on every process: no buckets
        while ((std::size_t(1) << bits_) < n) ++bits_;
        const std::size_t buckets = std::size_t(1) << bits_;
        // Region 0: the balls, each part's counts and the starts (sized by n, parts and buckets:
        // the same on every process, and for every build of the same item count); then the
        // entries each part lists for each owner (P x P sizes).
        const std::size_t balls_at = 0, counts_at = balls_at + n * sizeof(ball);
        const std::size_t offsets_at = counts_at + parts * buckets * sizeof(std::uint32_t);
        const std::size_t sizes_at = (offsets_at + (buckets + 1) * sizeof(std::uint32_t) + 7) / 8 * 8;
        std::byte* const r0 = team.region(0, sizes_at + parts * parts * sizeof(std::uint64_t));
        ball* const balls = reinterpret_cast<ball*>(r0 + balls_at);
        std::uint32_t* const counts = reinterpret_cast<std::uint32_t*>(r0 + counts_at);
        std::uint32_t* const offsets = reinterpret_cast<std::uint32_t*>(r0 + offsets_at);
        std::uint64_t* const sizes = reinterpret_cast<std::uint64_t*>(r0 + sizes_at); // [part][owner]
        // Region 1: each part's entries, its owners' lists one after another, `room_` a part.
        std::byte* r1 = team.region(1, parts * room_ * sizeof(entry));
        const auto publish = [&](std::byte* region) { // this part's lists into its room
            entry* to = reinterpret_cast<entry*>(region) + t * room_;
            for (std::size_t u = 0; u < parts; ++u) {
                const auto& list = lists_[u].entries;
                if (!list.empty()) std::memcpy(static_cast<void*>(to), list.data(), list.size() * sizeof(entry));
                to += list.size();
            }
        };
        std::string failure;
        try {
            // Pass 1 over this part's items: its balls, its counts, its entries by owner.
            if (lists_.size() != parts) lists_.resize(parts);
            std::uint32_t* count = counts + t * buckets;
            std::fill(count, count + buckets, 0u);
            hash_items(centres, radii, bounds[t], bounds[t + 1], parts, count, lists_.data(), balls);
            std::size_t mine = 0;
            for (std::size_t u = 0; u < parts; ++u) mine += (sizes[t * parts + u] = lists_[u].entries.size());
            if (mine <= room_) publish(r1);
        } catch (const std::exception& e) {
            failure = e.what();
        } catch (...) {
            failure = "an unknown exception";
        }
        if (!failure.empty()) failure = "photon::hash_grid::build_shared: " + failure;
        team.sync(failure);
        // Every part's sizes are in: all decide alike whether the rooms must grow, and the total.
        std::size_t most = 0, total = 0;
        for (std::size_t a = 0; a < parts; ++a) {
            std::size_t part = 0;
            for (std::size_t u = 0; u < parts; ++u) part += std::size_t(sizes[a * parts + u]);
            most = std::max(most, part);
            total += part;
        }
        if (total >= std::numeric_limits<std::uint32_t>::max())
            throw std::length_error("photon::hash_grid: 2^32 (item, cell) entries or more");
        if (most > room_) { // grown (collectively), and every part lists its entries again
            room_ = std::max(most + most / 4, 2 * room_);
            r1 = team.region(1, parts * room_ * sizeof(entry));
            publish(r1);
            team.sync({});
        }
        std::uint32_t* const items =
            reinterpret_cast<std::uint32_t*>(team.region(2, std::max<std::size_t>(total, 1) * sizeof(std::uint32_t)));
        // This process's block of buckets, [first(t), first(t + 1)): the buckets h with
        // owner_of(h) = t. Its entries start after the blocks before it (the sizes say how many).
        const auto first = [&](std::size_t u) { return (u * buckets + parts - 1) / parts; }; // ceil(u 2^bits / P)
        std::size_t at = 0;
        for (std::size_t u = 0; u < t; ++u)
            for (std::size_t a = 0; a < parts; ++a) at += std::size_t(sizes[a * parts + u]);
        // The starts of this block's buckets; each part's count there becomes its next slot, as in
        // `build` (a bucket's counts are read by its owner only).
        for (std::size_t b = first(t), b1 = first(t + 1); b < b1; ++b) {
            offsets[b] = std::uint32_t(at);
            for (std::size_t a = 0; a < parts; ++a) at += std::exchange(counts[a * buckets + b], std::uint32_t(at));
        }
        if (t + 1 == parts) offsets[buckets] = std::uint32_t(total);
        // The scatter: every part's entries for this block, part by part, each in item order.
        for (std::size_t a = 0; a < parts; ++a) {
            const entry* from = reinterpret_cast<const entry*>(r1) + a * room_;
            for (std::size_t u = 0; u < t; ++u) from += sizes[a * parts + u];
            std::uint32_t* next = counts + a * buckets;
            for (const entry* e = from, *end = from + sizes[a * parts + t]; e != end; ++e) items[next[e->bucket]++] = e->item;
        }
        team.sync({});
        offsets_view_ = offsets, items_view_ = items, balls_view_ = balls;
    }

    /// The cell size (twice the largest radius; 0 when empty).
    [[nodiscard]] double cell_size() const noexcept { return cell_; }

private:
    struct ball;       // the grid's copy of an item's centre and squared radius (below)
    struct entry_list; // a pass-1 list of (bucket, item) entries (below)

    /// The items' bounds and the cell size (twice the largest radius), and (`write_balls`) the
    /// grid's own copy of the balls; false when no item is valid.
    template <bool write_balls = true>
    bool bound(std::span<const dvec3> centres, std::span<const double> radii, std::size_t n, std::size_t parts) {
        struct box {
            dvec3 lo{0.0}, hi{0.0};
            double largest = 0.0;
            bool any = false;
        };
        std::vector<box> boxes(parts);
        if constexpr (write_balls) balls_.resize(n);
        each_part(parts, [&](std::size_t t) {
            box b; // local, written back once: neighbouring boxes share a cache line
            for (std::size_t i = n * t / parts; i < n * (t + 1) / parts; ++i) {
                if constexpr (write_balls) balls_[i] = {centres[i], radii[i] * radii[i]}; // an invalid item is in no bucket: never read
                if (!valid(centres[i], radii[i])) continue;
                b.largest = std::max(b.largest, radii[i]);
                if (!b.any) b.lo = b.hi = centres[i];
                b.lo = glm::min(b.lo, centres[i]);
                b.hi = glm::max(b.hi, centres[i]);
                b.any = true;
            }
            boxes[t] = b;
        });
        bool any = false; // min and max are exact: the parts' order does not matter
        for (const box& b : boxes) {
            if (!b.any) continue;
            lo_ = any ? glm::min(lo_, b.lo) : b.lo;
            hi_ = any ? glm::max(hi_, b.hi) : b.hi;
            cell_ = std::max(cell_, 2.0 * b.largest);
            any = true;
        }
        if (!any) return false;
        qlo_ = lo_ - dvec3(2 * cell_);
        qhi_ = hi_ + dvec3(2 * cell_);
        // A denormal cell's inverse is capped, so that a product is never 0 x infinity.
        per_cell_ = std::min(1.0 / cell_, std::numeric_limits<double>::max());
        return true;
    }

    /// Pass 1 of the counting sort over the items [i0, i1): each (bucket, item) entry listed in
    /// lists[u], u the bucket's owner of `parts` (its block: bucket b is owner b parts / 2^bits'),
    /// in item order, and counted in count[bucket]; the lists are emptied first. `balls`, when
    /// given, gets the items' balls too (`build_shared`'s, which has no bounds pass of its own).
    void hash_items(std::span<const dvec3> centres, std::span<const double> radii, std::size_t i0, std::size_t i1,
                    std::size_t parts, std::uint32_t* count, entry_list* lists, ball* balls) const {
        for (std::size_t u = 0; u < parts; ++u) lists[u].entries.clear();
        for (std::size_t i = i0; i < i1; ++i) {
            if (balls) balls[i] = {centres[i], radii[i] * radii[i]};
            for_buckets(centres[i], radii[i], [&](std::size_t h) {
                lists[parts == 1 ? 0 : (h * parts) >> bits_].entries.push_back({std::uint32_t(h), std::uint32_t(i)});
                ++count[h];
            });
        }
    }

    /// Calls f(t) for t in [0, parts), on `parts` threads.
    template <class F>
    static void each_part(std::size_t parts, F&& f) {
        parallel_for(parts, unsigned(parts), 1, [&](std::size_t t, std::size_t) { f(t); });
    }

    /// The starts: offsets_[b] = the entries of buckets before b, and counts_[t * buckets + b]
    /// (range t's count in bucket b) becomes range t's first slot there: the ranges before t in
    /// bucket b come first. On the threads: each takes a block of buckets, sums it, and after a
    /// scan of the blocks' sums writes its starts (integer sums: exact in any order).
    void prefix(std::size_t parts, std::size_t buckets) {
        const std::size_t blocks = parts == 1 ? 1 : std::min<std::size_t>(parts * 4, buckets);
        std::vector<std::size_t> sums(blocks + 1, 0);
        const auto block = [&](std::size_t k) { return std::pair{buckets * k / blocks, buckets * (k + 1) / blocks}; };
        parallel_for(blocks, unsigned(parts), 1, [&](std::size_t k, std::size_t) {
            const auto [b0, b1] = block(k);
            std::size_t s = 0;
            for (std::size_t t = 0; t < parts; ++t) {
                const std::uint32_t* count = counts_.data() + t * buckets;
                for (std::size_t b = b0; b < b1; ++b) s += count[b];
            }
            sums[k + 1] = s;
        });
        for (std::size_t k = 0; k < blocks; ++k) sums[k + 1] += sums[k];
        parallel_for(blocks, unsigned(parts), 1, [&](std::size_t k, std::size_t) {
            const auto [b0, b1] = block(k);
            std::uint32_t at = std::uint32_t(sums[k]); // < 2^32: the total was checked
            for (std::size_t b = b0; b < b1; ++b) {
                offsets_[b] = at;
                for (std::size_t t = 0; t < parts; ++t) at += std::exchange(counts_[t * buckets + b], at);
            }
        });
        offsets_[buckets] = std::uint32_t(sums[blocks]);
    }

    /// Calls visit(bucket) once for each distinct bucket of the cells item (c, r) overlaps.
    template <class Visit>
    void for_buckets(const dvec3& c, double r, Visit&& visit) const {
        if (!valid(c, r)) return;
        const auto a = cell_of(c - dvec3(r));
        const auto b = cell_of(c + dvec3(r));
        // A box of side 2 r <= 1 cell meets 2 cells a side, 3 when rounding puts an end just past a
        // cell boundary: at most 27 cells (room for 64).
        std::array<std::size_t, 64> seen; // the first k are set
        std::uint64_t mask = 0;           // bit h mod 64 of each seen h: most new buckets skip the search
        std::size_t k = 0;
        for (std::int64_t z = a[2]; z <= b[2]; ++z)
            for (std::int64_t y = a[1]; y <= b[1]; ++y)
                for (std::int64_t x = a[0]; x <= b[0]; ++x) {
                    const std::size_t h = hash(x, y, z);
                    const std::uint64_t bit = std::uint64_t(1) << (h & 63);
                    // Two of its cells may hash alike: the item is listed once a bucket.
                    if ((mask & bit) && std::find(seen.begin(), seen.begin() + std::ptrdiff_t(k), h) != seen.begin() + std::ptrdiff_t(k))
                        continue;
                    mask |= bit;
                    if (k < seen.size()) seen[k++] = h;
                    visit(h);
                }
    }

    [[nodiscard]] static bool valid(const dvec3& c, double r) noexcept {
        return is_finite(c) && std::isfinite(r) && r > 0.0;
    }

    /// The cell of a finite point. Any function of x that never decreases as x grows (axis by axis)
    /// would do, since the items and the queries meet the same one: an item lists the cells from
    /// its box's low corner's to its high corner's, and a point in the box falls between them. So
    /// the offset is multiplied by 1 / cell, not divided by the cell (the quotient's rounding does
    /// not matter), and floored by a conversion, not by glm::floor, which the distribution's x86-64
    /// baseline (no SSE4.1) emulates: a build of 19,200 items took 1.19 ms against 1.40, and
    /// SPPM's grid stage 12 % less time (docs/performance.md, "Past one process").
    [[nodiscard]] std::array<std::int64_t, 3> cell_of(const dvec3& x) const noexcept {
        // Clamped a cell beyond the items' bounds: a far point maps to an edge cell, never overflows.
        const dvec3 q = glm::clamp(x, qlo_, qhi_);
        // And at most 2^53 cells from lo_ (where doubles still count whole cells exactly): items
        // a 10^300 apart with radii of 10^-300 would divide to infinity, and converting that to an
        // integer is undefined. Both sides of a query meet the same clamp, so nothing is lost.
        // (q - lo_ is finite and per_cell_ finite and > 0: the product is never NaN.)
        constexpr double most = 9007199254740992.0; // 2^53
        const dvec3 g = glm::clamp((q - lo_) * per_cell_, dvec3(-most), dvec3(most));
        std::array<std::int64_t, 3> c;
        for (glm::length_t a = 0; a < 3; ++a) {
            const std::int64_t t = std::int64_t(g[a]); // toward zero, exact: |g| <= 2^53
            c[std::size_t(a)] = t - (double(t) > g[a] ? 1 : 0);
        }
        return c;
    }

    [[nodiscard]] std::size_t hash(std::int64_t x, std::int64_t y, std::int64_t z) const noexcept {
        const std::uint64_t h = (std::uint64_t(x) * 73856093u) ^ (std::uint64_t(y) * 19349663u) ^
                                (std::uint64_t(z) * 83492791u);
        // Fibonacci hashing (Knuth 6.4): the top bits_ bits of h times 2^64 / golden ratio.
        return bits_ == 0 ? 0 : std::size_t((h * 0x9e37'79b9'7f4a'7c15ull) >> (64 - bits_));
    }

    dvec3 lo_{0.0}, hi_{0.0};
    dvec3 qlo_{0.0}, qhi_{0.0}; // where cell_of clamps a point: a cell beyond the items' bounds
    double cell_ = 0.0;
    double per_cell_ = 0.0; // 1 / cell_
    unsigned bits_ = 0; // 2^bits_ buckets
    std::vector<std::uint32_t> offsets_; // bucket b lists items_[offsets_[b], offsets_[b + 1])
    std::vector<std::uint32_t> items_;
    struct ball {
        dvec3 centre;
        double r2; // the radius squared
    };
    std::vector<ball> balls_; // item i's, for covering()
    // The build's scratch, kept for the next build:
    struct entry {
        std::uint32_t bucket, item;
    };
    // A list a cache line: pass 1 writes a list's end pointer at every entry, and lists of
    // different threads sharing a line bounced it between the cores (the 2-thread pass 1 took
    // 1.3x the 1-thread one's time for half the items each).
    struct alignas(64) entry_list {
        std::vector<entry> entries;
    };
    std::vector<std::uint32_t> counts_; // parts x buckets: a range's count, then its next slot
    std::vector<entry_list> cells_;     // parts x parts: range t's entries in owner u's buckets, in item order
    // What the queries read: the arrays above (`build`), or a team's regions (`build_shared`:
    // these views, valid until the team's next build).
    bool shared_ = false;
    const std::uint32_t* offsets_view_ = nullptr; // nullptr: no buckets
    const std::uint32_t* items_view_ = nullptr;
    const ball* balls_view_ = nullptr;
    // build_shared's: this process's entries by owner, and the room a part has for its entries in
    // region 1 (the same on every process: grown alike).
    std::vector<entry_list> lists_;
    std::size_t room_ = 0;
};

} // namespace photon
