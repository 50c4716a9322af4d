#pragma once
/// \file
/// `photon::mpi::sppm_rank_exchange`: the `sppm_exchange` (render/sppm_shard.hpp) of the ranks of a
/// `process_group`: rank r of R takes share {r, R}, and each round is the group's all-gather (a
/// status round: a rank that failed makes every rank throw `sharing_failure` at that round). So
/// `iterate_sharded(renderer, exchange)` on every rank gives every rank the one-process state of
/// its own pixels, and `gather_state(renderer, exchange)` of every pixel.
#include <photon/mpi/process_group.hpp>
#include <photon/render/sppm_shard.hpp>
#include <photon/render/sppm_wire.hpp>

#include <cstddef>
#include <span>
#include <vector>

namespace photon::mpi {

/// The all-gather of a process group, in `concatenating_exchange`'s shape.
struct group_gather {
    process_group* group; ///< must outlive the exchange
    void operator()(std::span<const std::byte> mine, std::vector<std::byte>& all, std::vector<std::size_t>& sizes) const {
        group->all_gather(mine, all, sizes);
    }
};

/// The SPPM exchange of MPI ranks (see the file comment).
using sppm_rank_exchange = concatenating_exchange<group_gather>;

/// The exchange of `group`'s ranks (a collective is made only when it is used).
[[nodiscard]] inline sppm_rank_exchange make_sppm_exchange(process_group& group) {
    static_assert(photon::sppm_exchange<sppm_rank_exchange>,
                  "photon::mpi::sppm_rank_exchange must satisfy photon::sppm_exchange");
    return sppm_rank_exchange(sppm_share{group.rank(), group.ranks()}, group_gather{&group});
}

} // namespace photon::mpi
