#pragma once
/// \file
/// `photon::mpi::shared_rounds`: status rounds (collective.hpp) whose bytes go through memory the
/// ranks share, for ranks that all run on one machine. Conventions:
/// - a round is a status round's first half (every rank's code and byte count, one MPI_Allgather:
///   a failed rank stops every rank there, as in every round of photon/mpi/), then each rank copies
///   its bytes into its own segment of one MPI-3 shared-memory window, a barrier, and every rank
///   reads every rank's bytes where they lie: the parts returned are views into the segments,
///   valid until this object's next round;
/// - so a part is copied once (into the window), not by the transport into every rank's buffer:
///   MPI_Allgatherv of an SPPM iteration's 2 x 1 MB on 2 ranks of this machine took 3-4x the
///   copy (docs/performance.md, "The rounds through shared memory");
/// - a rank writes its segment only after the round's MPI_Allgather, which no rank leaves before
///   every rank has entered the round, so no rank is still reading the last round's views; the
///   writes are made visible by MPI_Win_sync, the barrier, and MPI_Win_sync (the MPI-3 shared
///   memory model's pattern, the window locked once for the object's life);
/// - the segments grow, all alike and collectively, when a round's largest part does not fit
///   (every rank knows every size after the heads, so all decide the same), to at least twice their
///   size; a rank that cannot allocate tells the others in a status round, so none is left at the
///   barrier;
/// - made by every rank, and freed by every rank at the same point (freeing the window is a
///   collective).
#include <photon/mpi/collective.hpp>

#include <mpi.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <exception>
#include <span>
#include <string>
#include <vector>

namespace photon::mpi {

namespace detail {
/// Collective: a shared-memory window over `comm` with `mine` bytes in this rank's block (each
/// rank's block in its own pages when `noncontiguous`), locked for its life (so that MPI_Win_sync
/// orders loads and stores around a barrier); throws on an MPI error.
inline MPI_Win locked_shared_window(MPI_Comm comm, std::size_t mine, bool noncontiguous) {
    MPI_Info info = MPI_INFO_NULL;
    if (noncontiguous) {
        checked(MPI_Info_create(&info), "MPI_Info_create");
        MPI_Info_set(info, "alloc_shared_noncontig", "true");
    }
    void* base = nullptr;
    MPI_Win window = MPI_WIN_NULL;
    const int status = MPI_Win_allocate_shared(MPI_Aint(mine), 1, info, comm, &base, &window);
    if (info != MPI_INFO_NULL) MPI_Info_free(&info);
    checked(status, "MPI_Win_allocate_shared");
    checked(MPI_Win_lock_all(MPI_MODE_NOCHECK, window), "MPI_Win_lock_all");
    return window;
}

/// Rank `r`'s block of a shared window, as mapped in this process.
inline std::byte* shared_block(MPI_Win window, int r) {
    MPI_Aint size = 0;
    int unit = 0;
    void* at = nullptr;
    checked(MPI_Win_shared_query(window, r, &size, &unit, &at), "MPI_Win_shared_query");
    return static_cast<std::byte*>(at);
}

/// Collective: unlocks and frees `window`, if any (MPI_WIN_NULL after).
inline void free_shared_window(MPI_Win& window) noexcept {
    if (window == MPI_WIN_NULL) return;
    MPI_Win_unlock_all(window);
    MPI_Win_free(&window);
    window = MPI_WIN_NULL;
}

/// Collective: runs `make` (a window's allocation, which may fail on some ranks only), then a
/// status round in which a rank whose `make` threw makes every rank throw, with its message.
template <class Make>
void made_on_every_rank(MPI_Comm comm, Make&& make) {
    std::string error;
    try {
        make();
    } catch (const std::exception& e) {
        error = e.what();
    }
    std::vector<std::byte> all;
    std::vector<std::size_t> sizes;
    status_round(comm, error.empty() ? 0 : 1, std::as_bytes(std::span(error.data(), error.size())), all, sizes);
}
} // namespace detail

/// Collective: whether every rank of `comm` can share memory with every other one (they run on
/// one machine: MPI_Comm_split_type's shared-memory group is all of `comm`), on every rank alike.
[[nodiscard]] inline bool on_one_machine(MPI_Comm comm) {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    MPI_Comm local = MPI_COMM_NULL;
    detail::checked(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &local), "MPI_Comm_split_type");
    int here = 0;
    MPI_Comm_size(local, &here);
    MPI_Comm_free(&local);
    // Every rank's answer, so that all agree even if the machine's groups were uneven.
    int mine = here == ranks ? 1 : 0, all = 0;
    detail::checked(MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce");
    return all == 1;
}

/// Rounds through a shared-memory window (see the file comment); `comm`'s ranks must all be on one
/// machine (`on_one_machine`).
class shared_rounds {
public:
    /// The rounds of `comm`'s ranks, made by every rank (no memory yet: the first round with bytes
    /// allocates it, collectively).
    explicit shared_rounds(MPI_Comm comm) : comm_(comm) {
        int rank = 0, ranks = 1;
        MPI_Comm_rank(comm, &rank);
        MPI_Comm_size(comm, &ranks);
        rank_ = std::size_t(rank);
        segments_.assign(std::size_t(ranks), nullptr);
    }
    shared_rounds(const shared_rounds&) = delete;
    shared_rounds& operator=(const shared_rounds&) = delete;
    /// Collective: frees the window.
    ~shared_rounds() { release(); }

    /// Collective: every rank's bytes in rank order, as views into the window (valid until the next
    /// round); throws `sharing_failure` on every rank when some rank failed (`code` != 0 with
    /// `mine` its message, as `status_round`).
    [[nodiscard]] std::span<const std::span<const std::byte>> all_gather(std::span<const std::byte> mine, int code = 0) {
        (void)detail::round_heads(comm_, code, mine, sizes_);
        parts_.assign(sizes_.size(), {});
        const std::size_t largest = *std::max_element(sizes_.begin(), sizes_.end());
        if (largest == 0) return parts_; // nothing to share: the heads were the round
        // Grown by at least doubling: an SPPM run's camera parts, then its larger photon parts, then
        // those a little larger still, each made the window again at first.
        if (largest > capacity_) grow(std::max(largest + largest / 4, 2 * capacity_));
        if (!mine.empty()) std::memcpy(segments_[rank_], mine.data(), mine.size());
        detail::checked(MPI_Win_sync(window_), "MPI_Win_sync");
        detail::checked(MPI_Barrier(comm_), "MPI_Barrier");
        detail::checked(MPI_Win_sync(window_), "MPI_Win_sync");
        for (std::size_t r = 0; r < sizes_.size(); ++r) parts_[r] = {segments_[r], sizes_[r]};
        return parts_;
    }

    /// Bytes a segment holds (each rank's alike; 0 before the first round with bytes).
    [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }

private:
    /// Collective: segments of `bytes` each, the last round's views dropped (every rank is past
    /// reading them: see the file comment); then a status round, in which a rank that could not
    /// allocate makes every rank throw.
    void grow(std::size_t bytes) {
        detail::made_on_every_rank(comm_, [&] {
            release();
            // Each segment in its own rank's pages (first touch: its writer's memory).
            window_ = detail::locked_shared_window(comm_, bytes, true);
            for (std::size_t r = 0; r < segments_.size(); ++r) segments_[r] = detail::shared_block(window_, int(r));
            capacity_ = bytes;
        });
    }

    /// Collective: frees the window, if any.
    void release() noexcept {
        detail::free_shared_window(window_);
        capacity_ = 0;
        std::fill(segments_.begin(), segments_.end(), nullptr);
    }

    MPI_Comm comm_;
    std::size_t rank_ = 0;
    MPI_Win window_ = MPI_WIN_NULL;
    std::size_t capacity_ = 0;
    std::vector<std::byte*> segments_; // each rank's segment, as mapped in this process
    std::vector<std::size_t> sizes_;
    std::vector<std::span<const std::byte>> parts_;
};

} // namespace photon::mpi
