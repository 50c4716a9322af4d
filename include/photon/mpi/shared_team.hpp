#pragma once
/// \file
/// `photon::mpi::shared_team`: the ranks of one machine as a `grid_team` (render/hash_grid.hpp),
/// so that SPPM's ranks build each iteration's hash grid once, together, in memory they share
/// (`hash_grid::build_shared`) instead of each its own. Conventions of photon/mpi/:
/// - a region is one MPI-3 shared-memory window (MPI_Win_allocate_shared, all of it in rank 0's
///   allocation, so every rank sees one contiguous block at its own address; the region starts at
///   its first cache line), locked once for its
///   life (MPI_Win_lock_all), so that MPI_Win_sync orders the ranks' loads and stores around a sync;
/// - `sync` is a status round (collective.hpp): its MPI_Allgather is the barrier (no rank leaves
///   it before every rank has entered it), with MPI_Win_sync before and after; a rank's failure
///   travels in it as in every round, so every rank throws `sharing_failure` with the lowest failed
///   rank's message, and a rank that failed elsewhere (whose next collective is `fail`, a status
///   round too) meets the others there;
/// - a region asked no larger than it is costs nothing; growing it (every rank alike, since all
///   ask the same) starts with a status round, so a rank that failed before it stops every rank
///   there instead of leaving them in MPI_Win_allocate_shared, then makes a window of at least
///   twice the size, and reports a failed allocation in a status round;
/// - made and freed by every rank at the same point (freeing the windows is collective).
#include <photon/mpi/collective.hpp>
#include <photon/mpi/shared_rounds.hpp>
#include <photon/render/hash_grid.hpp>

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace photon::mpi {

/// The ranks of `comm`, all on one machine (`on_one_machine`), as a grid team (see the file comment).
class shared_team final : public grid_team {
public:
    /// The team of `comm`'s ranks, made by every rank (no memory yet: a region is made when first
    /// asked for, collectively).
    explicit shared_team(MPI_Comm comm) : comm_(comm) {
        int rank = 0, ranks = 1;
        MPI_Comm_rank(comm, &rank);
        MPI_Comm_size(comm, &ranks);
        rank_ = unsigned(rank);
        ranks_ = unsigned(ranks);
    }
    shared_team(const shared_team&) = delete;
    shared_team& operator=(const shared_team&) = delete;
    /// Collective: frees the windows.
    ~shared_team() override {
        for (region_window& r : regions_) release(r);
    }

    [[nodiscard]] unsigned rank() const noexcept override { return rank_; }
    [[nodiscard]] unsigned ranks() const noexcept override { return ranks_; }

    /// Region k of at least `bytes` (see the file comment); collective only when it grows.
    [[nodiscard]] std::byte* region(std::size_t k, std::size_t bytes) override {
        if (k >= regions_.size()) throw std::invalid_argument("photon::mpi::shared_team: region " + std::to_string(k));
        region_window& r = regions_[k];
        if (bytes <= r.capacity && r.base != nullptr) return r.base;
        check(comm_); // a rank that failed stops every rank here, before the window's collective
        grow(r, std::max({bytes, 2 * r.capacity, std::size_t(64)}));
        return r.base;
    }

    /// Collective: a barrier that makes every rank's writes to the regions visible to every rank;
    /// throws `sharing_failure` on every rank when one passes a `failure`.
    void sync(std::string_view failure) override {
        for (region_window& r : regions_)
            if (r.window != MPI_WIN_NULL) detail::checked(MPI_Win_sync(r.window), "MPI_Win_sync");
        (void)detail::round_heads(comm_, failure.empty() ? 0 : 1, std::as_bytes(std::span(failure.data(), failure.size())),
                                  sizes_);
        for (region_window& r : regions_)
            if (r.window != MPI_WIN_NULL) detail::checked(MPI_Win_sync(r.window), "MPI_Win_sync");
    }

private:
    struct region_window {
        MPI_Win window = MPI_WIN_NULL;
        std::byte* base = nullptr; // rank 0's block, as mapped in this process
        std::size_t capacity = 0;
    };

    /// Collective: `r` made again with `bytes` (its old window freed: every rank is past reading
    /// it, since all are here); then a status round, in which a rank that could not allocate makes
    /// every rank throw.
    void grow(region_window& r, std::size_t bytes) {
        detail::made_on_every_rank(comm_, [&] {
            release(r);
            // 64 bytes more, to start the region on a cache line: each rank maps the window at its
            // own address but at the same offset from a page, so every rank skips the same bytes.
            r.window = detail::locked_shared_window(comm_, rank_ == 0 ? bytes + 64 : 0, false);
            std::byte* const block = detail::shared_block(r.window, 0);
            r.base = block + (64 - reinterpret_cast<std::uintptr_t>(block) % 64) % 64;
            r.capacity = bytes;
        });
    }

    /// Collective: frees `r`'s window, if any.
    static void release(region_window& r) noexcept {
        detail::free_shared_window(r.window);
        r.base = nullptr;
        r.capacity = 0;
    }

    MPI_Comm comm_;
    unsigned rank_ = 0, ranks_ = 1;
    std::array<region_window, grid_team::regions> regions_{};
    std::vector<std::size_t> sizes_;
};

} // namespace photon::mpi
