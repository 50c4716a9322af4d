// photon::mpi::shared_rounds and process_group::gather_views (photon/mpi/shared_rounds.hpp,
// process_group.hpp) under `mpirun -n R` on one machine. Every rank checks, and says
// "rank r of R: shared rounds equal MPI_Allgatherv's" only when all of it held:
// - the ranks are found on one machine, and a group made with the automatic transport shares
//   memory while one made with `messages` does not (with 2 ranks or more);
// - rounds of every rank's bytes (each byte a function of rank, round and place, so a part read
//   from the wrong segment, offset or round shows) arrive in rank order, equal to what
//   status_round's MPI_Allgatherv gives, through a sequence that makes the segments grow (a part
//   larger than the capacity, twice), holds empty parts on some ranks, and all-empty rounds;
// - a round's views hold its bytes until the next round: each rank re-reads them just before
//   its next round and must find them unchanged (a rank that wrote its next part before every
//   rank had entered that round would change them);
// - a rank that fails in a shared round (code != 0, its message as the bytes) makes every rank
//   throw sharing_failure naming that rank with the message, and the rounds go on afterwards.
//   shared_rounds
#include <photon/mpi/collective.hpp>
#include <photon/mpi/environment.hpp>
#include <photon/mpi/process_group.hpp>
#include <photon/mpi/shared_rounds.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

std::byte byte_at(unsigned rank, unsigned round, std::size_t i) {
    return std::byte(static_cast<unsigned char>((rank * 131u + round * 17u + i * 7u + i / 251u) & 0xffu));
}

std::vector<std::byte> part_of(unsigned rank, unsigned round, std::size_t size) {
    std::vector<std::byte> b(size);
    for (std::size_t i = 0; i < size; ++i) b[i] = byte_at(rank, round, i);
    return b;
}

void require(bool ok, const std::string& what) {
    if (!ok) throw std::runtime_error(what);
}

} // namespace

int main(int argc, char** argv) {
    const photon::mpi::environment mpi(argc, argv);
    const unsigned rank = mpi.rank(), ranks = mpi.ranks();
    const std::string me = "rank " + std::to_string(rank) + " of " + std::to_string(ranks);
    try {
        require(photon::mpi::on_one_machine(mpi.world()), "the ranks of one machine were not found on one machine");
        photon::mpi::process_group automatic(mpi);
        photon::mpi::process_group messages(mpi, photon::mpi::round_transport::messages);
        require(automatic.shares_memory() == (ranks > 1), "the automatic group's transport");
        require(!messages.shares_memory(), "the messages group shares memory");

        photon::mpi::shared_rounds rounds(mpi.world());
        // Sizes by round: growth from nothing, empty parts on odd ranks, an all-empty round, a part
        // past the capacity (which is 1.25 x the largest part so far), then small again.
        const std::vector<std::size_t> sizes = {0, 10, 1000, 1000, 0, 5000, 70'000, 3, 0, 200'000, 17};
        std::vector<std::span<const std::byte>> last; // the last round's views, re-read before the next
        std::vector<std::vector<std::byte>> expected_last;
        std::size_t grown = 0, capacity = 0;
        for (unsigned k = 0; k < sizes.size(); ++k) {
            for (std::size_t r = 0; r < last.size(); ++r)
                require(std::equal(last[r].begin(), last[r].end(), expected_last[r].begin(), expected_last[r].end()),
                        "round " + std::to_string(k - 1) + ": rank " + std::to_string(r) + "'s part changed before the next round");
            const std::size_t size = rank % 2 == 1 && k % 3 == 1 ? 0 : sizes[k] + rank;
            const std::vector<std::byte> mine = part_of(rank, k, sizes[k] == 0 ? 0 : size);
            const auto parts = rounds.all_gather(mine);
            std::vector<std::byte> all;
            std::vector<std::size_t> counts;
            photon::mpi::status_round(mpi.world(), 0, mine, all, counts);
            require(parts.size() == ranks && counts.size() == ranks, "round " + std::to_string(k) + ": a part a rank");
            std::size_t at = 0, largest = 0;
            last.assign(parts.begin(), parts.end());
            expected_last.clear();
            for (unsigned r = 0; r < ranks; ++r) {
                const std::span<const std::byte> gathered(all.data() + at, counts[r]);
                at += counts[r];
                require(std::equal(parts[r].begin(), parts[r].end(), gathered.begin(), gathered.end()),
                        "round " + std::to_string(k) + ": rank " + std::to_string(r) + "'s part differs from MPI_Allgatherv's");
                const std::size_t want = r % 2 == 1 && k % 3 == 1 ? 0 : sizes[k] + r;
                require(parts[r].size() == (sizes[k] == 0 ? 0 : want), "round " + std::to_string(k) + ": a part's size");
                expected_last.emplace_back(gathered.begin(), gathered.end());
                largest = std::max(largest, parts[r].size());
            }
            if (rounds.capacity() > capacity) ++grown;
            capacity = rounds.capacity();
            require(capacity >= largest, "round " + std::to_string(k) + ": the segments are smaller than a part");
        }
        require(grown >= 3, "the segments grew " + std::to_string(grown) + " times, expected 3 or more");

        // The group's views, both ways: the same bytes.
        for (unsigned k = 0; k < 3; ++k) {
            const std::vector<std::byte> mine = part_of(rank, 100 + k, 4096 * (k + 1) + rank);
            std::vector<std::vector<std::byte>> via_shared;
            for (const auto part : automatic.gather_views(mine)) via_shared.emplace_back(part.begin(), part.end());
            const auto via_messages = messages.gather_views(mine);
            require(via_messages.size() == via_shared.size(), "the groups' part counts");
            for (std::size_t r = 0; r < via_shared.size(); ++r)
                require(std::equal(via_shared[r].begin(), via_shared[r].end(), via_messages[r].begin(), via_messages[r].end()),
                        "the groups' parts differ");
        }

        // A failure in a shared round: the last rank fails, every rank throws its message.
        const unsigned bad = ranks - 1;
        const std::string message = "injected failure in a shared round";
        bool thrown = false;
        try {
            if (rank == bad)
                (void)rounds.all_gather(std::as_bytes(std::span(message.data(), message.size())), 3);
            else
                (void)rounds.all_gather(part_of(rank, 200, 64));
        } catch (const photon::sharing_failure& e) {
            thrown = true;
            require(e.rank == bad && e.code == 3 && std::string(e.what()).find(message) != std::string::npos,
                    std::string("the failure arrived as '") + e.what() + "'");
        }
        require(thrown, "a rank failed in a shared round, yet this rank did not throw");
        // And the rounds go on.
        const auto after = rounds.all_gather(part_of(rank, 201, 99));
        for (unsigned r = 0; r < ranks; ++r) {
            const auto want = part_of(r, 201, 99);
            require(std::equal(after[r].begin(), after[r].end(), want.begin(), want.end()), "the round after the failure");
        }
        std::printf("%s: shared rounds equal MPI_Allgatherv's\n", me.c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shared_rounds: %s: %s\n", me.c_str(), e.what());
        return 1;
    }
}
