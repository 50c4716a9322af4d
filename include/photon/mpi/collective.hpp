#pragma once
/// \file
/// `status_round`: the one collective photon/mpi/ is built of. Every rank says how it is (0: well;
/// otherwise the exit status it failed with) and how many bytes it brings, in one MPI_Allgather of
/// the same shape whatever the call site; then either every rank's bytes travel (MPI_Allgatherv to
/// all, or MPI_Gatherv to the root), or, when some rank failed, the message of the lowest failed
/// rank is broadcast and every rank throws `sharing_failure` with it. Since a failed rank's next
/// call is a round too (`fail`), it always meets the others at their next collective: a failure
/// never leaves them waiting, and every rank leaves by the same exception.
#include <photon/mpi/environment.hpp>
#include <photon/trace/batch_sharing.hpp>

#include <mpi.h>

#include <climits>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace photon::mpi {

/// Where a round's bytes go: to every rank, or to the root (rank 0) only.
enum class destination { everyone, root };

namespace detail {
inline void checked(int status, const char* what) {
    if (status != MPI_SUCCESS) throw std::runtime_error(std::string("photon::mpi: ") + what + " failed");
}
} // namespace detail

namespace detail {
/// A status round's first half (see the file comment): every rank's code and byte count, in one
/// MPI_Allgather; throws `sharing_failure` on every rank when some rank's code is not 0 (after the
/// lowest failed rank's message is broadcast), and when the round's bytes exceed what MPI counts.
/// Sets `sizes` (each rank's count) and returns their total.
inline std::uint64_t round_heads(MPI_Comm comm, int code, std::span<const std::byte> mine, std::vector<std::size_t>& sizes) {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    const std::uint64_t head[2] = {static_cast<std::uint64_t>(static_cast<std::int64_t>(code)), mine.size()};
    std::vector<std::uint64_t> heads(2 * std::size_t(ranks));
    checked(MPI_Allgather(head, 2, MPI_UINT64_T, heads.data(), 2, MPI_UINT64_T, comm), "MPI_Allgather");
    int failed = -1;
    std::uint64_t total = 0;
    for (int r = 0; r < ranks; ++r) {
        if (failed < 0 && heads[2 * r] != 0) failed = r;
        total += heads[2 * r + 1];
    }
    if (failed >= 0) {
        // The lowest failed rank's message, to everyone; then all throw alike.
        const std::uint64_t length = std::min<std::uint64_t>(heads[2 * failed + 1], 1 << 16);
        std::string message(static_cast<std::size_t>(length), '\0');
        if (rank == failed && length > 0) message.assign(reinterpret_cast<const char*>(mine.data()), length);
        if (length > 0) checked(MPI_Bcast(message.data(), int(length), MPI_CHAR, failed, comm), "MPI_Bcast");
        throw sharing_failure(unsigned(failed), message, static_cast<int>(static_cast<std::int64_t>(heads[2 * failed])));
    }
    // Every rank sees the same heads, so every rank refuses an oversize round alike.
    if (total > std::uint64_t(INT_MAX))
        throw sharing_failure(0, "photon::mpi: a round of " + std::to_string(total) + " bytes is more than MPI counts");
    sizes.resize(std::size_t(ranks));
    for (int r = 0; r < ranks; ++r) sizes[std::size_t(r)] = static_cast<std::size_t>(heads[2 * r + 1]);
    return total;
}
} // namespace detail

/// One status round (see the file comment): `code` 0 with `mine` the bytes this rank brings, or
/// `code` != 0 with `mine` its failure message. `all` gets the bytes in rank order (at the root
/// only when `to` is root) and `sizes` each rank's count. Throws `sharing_failure` on every rank
/// when any rank's code is not 0.
inline void status_round(MPI_Comm comm, int code, std::span<const std::byte> mine, std::vector<std::byte>& all,
                         std::vector<std::size_t>& sizes, destination to = destination::everyone) {
    const std::uint64_t total = detail::round_heads(comm, code, mine, sizes);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    const std::size_t n = sizes.size();
    std::vector<int> counts(n), offsets(n);
    int at = 0;
    for (std::size_t r = 0; r < n; ++r) {
        counts[r] = static_cast<int>(sizes[r]);
        offsets[r] = at;
        at += counts[r];
    }
    const bool receives = to == destination::everyone || rank == 0;
    all.resize(receives ? std::size_t(total) : 0);
    void* send = const_cast<std::byte*>(mine.data()); // MPI-3 takes const void*; older headers not
    if (to == destination::everyone)
        detail::checked(MPI_Allgatherv(send, int(mine.size()), MPI_BYTE, all.data(), counts.data(), offsets.data(),
                                       MPI_BYTE, comm),
                        "MPI_Allgatherv");
    else
        detail::checked(MPI_Gatherv(send, int(mine.size()), MPI_BYTE, all.data(), counts.data(), offsets.data(),
                                    MPI_BYTE, 0, comm),
                        "MPI_Gatherv");
}

/// A round with no bytes: throws `sharing_failure` on every rank when some rank failed.
inline void check(MPI_Comm comm) {
    std::vector<std::byte> all;
    std::vector<std::size_t> sizes;
    status_round(comm, 0, {}, all, sizes);
}

/// This rank failed with exit status `code` (not 0) and `message`: tells every rank, in the round
/// the others are at. Always throws `sharing_failure` (the lowest failed rank's).
[[noreturn]] inline void fail(MPI_Comm comm, int code, std::string_view message) {
    std::vector<std::byte> all;
    std::vector<std::size_t> sizes;
    status_round(comm, code == 0 ? 1 : code,
                 std::span<const std::byte>(reinterpret_cast<const std::byte*>(message.data()), message.size()), all,
                 sizes);
    throw std::logic_error("photon::mpi::fail: a failed round did not throw"); // never reached
}

} // namespace photon::mpi
