#pragma once
/// \file
/// `photon::mpi::sppm_rank_exchange`: the `sppm_exchange` (render/sppm_shard.hpp) of the ranks of a
/// `process_group`: rank r of R takes share {r, R}, each round is the group's `gather_views` (a
/// status round: a rank that failed makes every rank throw `sharing_failure` at that round), and
/// the photon batches are handed out from the group's ticket counter as ranks come free (an
/// `sppm_claiming_exchange`). So `iterate_sharded(renderer, exchange)` on every rank gives every
/// rank the one-process state of its own pixels, and `gather_state(renderer, exchange)` of every
/// pixel.
#include <photon/mpi/process_group.hpp>
#include <photon/render/sppm_shard.hpp>
#include <photon/render/sppm_wire.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace photon::mpi {

/// The all-gather of a process group, in `concatenating_exchange`'s viewing shape (through
/// shared memory when the ranks share one machine: `process_group::gather_views`).
struct group_gather {
    process_group* group; ///< must outlive the exchange
    [[nodiscard]] sppm_parts operator()(std::span<const std::byte> mine) const { return group->gather_views(mine); }
};

/// A ticket of a process group's counter, in `ticketed_exchange`'s shape.
struct group_ticket {
    shared_counter* counter; ///< must outlive the exchange
    std::uint64_t operator()() const { return counter->take(); }
};

/// The SPPM exchange of MPI ranks (see the file comment).
using sppm_rank_exchange = ticketed_exchange<group_gather, group_ticket>;

/// Collective (it makes the group's ticket counter, the first time): the exchange of `group`'s ranks.
[[nodiscard]] inline sppm_rank_exchange make_sppm_exchange(process_group& group) {
    static_assert(photon::sppm_claiming_exchange<sppm_rank_exchange>,
                  "photon::mpi::sppm_rank_exchange must satisfy photon::sppm_claiming_exchange");
    return sppm_rank_exchange(sppm_share{group.rank(), group.ranks()}, group_gather{&group}, group_ticket{&group.tickets()});
}

} // namespace photon::mpi
