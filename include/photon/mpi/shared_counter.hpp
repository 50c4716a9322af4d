#pragma once
/// \file
/// `photon::mpi::shared_counter`: one 64-bit counter in rank 0's memory that every rank draws
/// from, `take()` returning its value and adding 1 (MPI_Fetch_and_op on a window, in a passive
/// epoch opened once: no rank waits for another to draw). Each value goes to one rank, once: the
/// tickets by which SPPM's photon batches (render/sppm_shard.hpp, `sppm_batch_tickets`) and a
/// shared photon pass's chunks (batch_exchange.hpp) are handed out as ranks come free
/// (core/ticket_rounds.hpp). Conventions of photon/mpi/: made and freed by
/// every rank at the same point (both are collectives; the process group makes it after a status
/// round, so a rank that failed before stops every rank there instead); drawn from the funneled
/// thread only. On one machine Open MPI's shared-memory window (osc sm) serves a draw without rank
/// 0's involvement; elsewhere an MPI may serve it when rank 0 next enters MPI (a draw then waits up
/// to one of rank 0's photon batches).
#include <photon/mpi/collective.hpp>

#include <mpi.h>

#include <cstdint>

namespace photon::mpi {

/// A counter at rank 0 that every rank draws from (see the file comment).
class shared_counter {
public:
    /// Collective: the counter of `comm`'s ranks, at 0.
    explicit shared_counter(MPI_Comm comm) {
        int rank = 0;
        MPI_Comm_rank(comm, &rank);
        void* memory = nullptr;
        detail::checked(MPI_Win_allocate(rank == 0 ? MPI_Aint(sizeof(std::uint64_t)) : 0, sizeof(std::uint64_t), MPI_INFO_NULL,
                                         comm, &memory, &window_),
                        "MPI_Win_allocate");
        // Rank 0 sets it to 0 in its own epoch; the barrier orders that before any rank's first draw.
        detail::checked(MPI_Win_lock_all(0, window_), "MPI_Win_lock_all");
        if (rank == 0) {
            const std::uint64_t zero = 0;
            detail::checked(MPI_Put(&zero, 1, MPI_UINT64_T, 0, 0, 1, MPI_UINT64_T, window_), "MPI_Put");
            detail::checked(MPI_Win_flush(0, window_), "MPI_Win_flush");
        }
        detail::checked(MPI_Barrier(comm), "MPI_Barrier");
    }
    shared_counter(const shared_counter&) = delete;
    shared_counter& operator=(const shared_counter&) = delete;
    /// Collective: frees the window.
    ~shared_counter() {
        MPI_Win_unlock_all(window_);
        MPI_Win_free(&window_);
    }

    /// The counter's value, which this call adds 1 to (atomically with every other rank's).
    [[nodiscard]] std::uint64_t take() {
        const std::uint64_t one = 1;
        std::uint64_t old = 0;
        detail::checked(MPI_Fetch_and_op(&one, &old, MPI_UINT64_T, 0, 0, MPI_SUM, window_), "MPI_Fetch_and_op");
        detail::checked(MPI_Win_flush(0, window_), "MPI_Win_flush");
        return old;
    }

private:
    MPI_Win window_ = MPI_WIN_NULL;
};

} // namespace photon::mpi
