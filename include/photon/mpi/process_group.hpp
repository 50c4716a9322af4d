#pragma once
/// \file
/// `photon::mpi::process_group`: what a program run under mpirun needs, on top of the environment:
/// the photon passes' `batch_exchange`, a ticket counter, checks, failure, an allgather of bytes
/// and a film whose rows are shared among the ranks. Every method is a collective (every rank
/// calls it, in the same order) built of status rounds (collective.hpp), so a rank that fails at
/// any point makes every rank throw `sharing_failure` with its message at the next collective, and
/// never hangs.
/// Row shares: rank r of R renders rows [H r / R, H (r + 1) / R) (row 0 on top), gathered at the
/// root in row order.
#include <photon/mpi/batch_exchange.hpp>
#include <photon/mpi/collective.hpp>
#include <photon/mpi/environment.hpp>
#include <photon/mpi/shared_counter.hpp>
#include <photon/mpi/shared_rounds.hpp>
#include <photon/mpi/shared_team.hpp>
#include <photon/render/film.hpp>
#include <photon/trace/batch_sharing.hpp>

#include <cstddef>
#include <cstring>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace photon::mpi {

/// How `process_group::gather_views` moves its bytes: through memory the ranks share when they
/// all run on one machine (`automatic`, shared_rounds.hpp; and then `team()` holds SPPM's visible
/// points and grid there too, shared_team.hpp), or always by MPI messages (`messages`: MPI_Allgatherv, what ranks
/// on several machines use anyway, and no team).
enum class round_transport { automatic, messages };

/// The ranks of MPI_COMM_WORLD working on one job (see the file comment).
class process_group {
public:
    /// Collective: the group of every rank (`transport`: every rank's alike, checked).
    explicit process_group(const environment& env, round_transport transport = round_transport::automatic)
        : comm_(env.world()), rank_(env.rank()), ranks_(env.ranks()) {
        // The largest of t and of -t in one reduction: they differ unless every rank's t is alike.
        const int mine[2] = {int(transport), -int(transport)};
        int most[2] = {0, 0};
        detail::checked(MPI_Allreduce(mine, most, 2, MPI_INT, MPI_MAX, comm_), "MPI_Allreduce");
        if (most[0] != -most[1]) throw std::invalid_argument("photon::mpi::process_group: the ranks asked for different round transports");
        if (transport == round_transport::automatic && ranks_ > 1 && on_one_machine(comm_)) {
            shared_ = std::make_unique<shared_rounds>(comm_);
            team_ = std::make_unique<shared_team>(comm_);
        }
    }

    [[nodiscard]] unsigned rank() const noexcept { return rank_; }
    [[nodiscard]] unsigned ranks() const noexcept { return ranks_; }
    [[nodiscard]] bool root() const noexcept { return rank_ == 0; }

    /// Collective (its first call): the exchange through which the ranks share photon passes
    /// (`threads`: this rank's, 0 meaning every hardware thread is resolved by the caller).
    [[nodiscard]] batch_exchange& sharing(unsigned threads) {
        if (!exchange_) exchange_ = std::make_unique<batch_exchange>(comm_, threads);
        return *exchange_;
    }
    /// The exchange, once `sharing` made it (else null).
    [[nodiscard]] const batch_exchange* exchange() const noexcept { return exchange_.get(); }

    /// Collective (its first call, after a status round): the counter from which the ranks draw
    /// tickets (shared_counter.hpp: SPPM's photon batches handed out as ranks come free).
    [[nodiscard]] shared_counter& tickets() {
        if (!tickets_) {
            check(); // a rank that failed stops every rank here, before the window's collective
            tickets_ = std::make_unique<shared_counter>(comm_);
        }
        return *tickets_;
    }

    /// Collective: throws `sharing_failure` on every rank when some rank failed.
    void check() { mpi::check(comm_); }

    /// This rank failed (exit status `code`, `message`): tells the others at their next collective
    /// and throws `sharing_failure` (the lowest failed rank's) here too.
    [[noreturn]] void fail(int code, std::string_view message) { mpi::fail(comm_, code, message); }

    /// Collective: every rank's bytes in rank order, to every rank (`sizes`: each rank's count).
    void all_gather(std::span<const std::byte> mine, std::vector<std::byte>& all, std::vector<std::size_t>& sizes) {
        status_round(comm_, 0, mine, all, sizes);
    }

    /// Collective: every rank's bytes in rank order, to every rank, as views valid until the
    /// group's next `gather_views`: read where they lie in memory the ranks share
    /// (shared_rounds.hpp) when they share one machine, else gathered by MPI_Allgatherv into the
    /// group's buffer (the same bytes either way).
    [[nodiscard]] std::span<const std::span<const std::byte>> gather_views(std::span<const std::byte> mine) {
        if (shared_) return shared_->all_gather(mine);
        status_round(comm_, 0, mine, all_, sizes_);
        parts_.resize(sizes_.size());
        std::size_t at = 0;
        for (std::size_t r = 0; r < sizes_.size(); ++r) {
            parts_[r] = std::span<const std::byte>(all_.data() + at, sizes_[r]);
            at += sizes_[r];
        }
        return parts_;
    }
    /// Whether `gather_views` goes through shared memory.
    [[nodiscard]] bool shares_memory() const noexcept { return shared_ != nullptr; }
    /// The ranks as a `grid_team` (shared_team.hpp), when they share memory (`shares_memory`);
    /// else null. For `iterate_sharded(renderer, exchange, group.team())`.
    [[nodiscard]] grid_team* team() noexcept { return team_.get(); }

    /// This rank's rows of a film `height` rows high: (first, count).
    [[nodiscard]] std::pair<int, int> rows(int height) const noexcept {
        const auto h = static_cast<std::size_t>(height < 0 ? 0 : height);
        const std::size_t first = share_begin(h, rank_, ranks_), end = share_begin(h, rank_ + 1, ranks_);
        return {int(first), int(end - first)};
    }

    /// Collective: every rank rendered its `rows(f.height())` of `f`; the root's `f` gets every
    /// rank's rows (the other ranks' `f` is left as it was).
    void gather_rows(film& f) {
        static_assert(std::is_trivially_copyable_v<dvec3> && sizeof(dvec3) == 3 * sizeof(double),
                      "photon::mpi::process_group: pixels travel as 3 doubles");
        const auto [first, count] = rows(f.height());
        const std::size_t width = std::size_t(f.width());
        const std::span<const dvec3> mine(f.pixels().data() + std::size_t(first) * width, std::size_t(count) * width);
        std::vector<std::byte> all;
        std::vector<std::size_t> sizes;
        status_round(comm_, 0, std::as_bytes(mine), all, sizes, destination::root);
        if (!root()) return;
        if (all.size() != f.pixels().size() * sizeof(dvec3))
            throw std::runtime_error("photon::mpi::gather_rows: the ranks' rows do not make the film");
        std::memcpy(f.pixels().data(), all.data(), all.size()); // rank order is row order
    }

    /// Collective: when every rank succeeded so far, `write()` runs at the root alone; returns on
    /// every rank once the root has written (a failed write fails every rank, by `fail`).
    template <class Write>
    void root_writes(Write&& write) {
        check();
        if (root()) write();
        check();
    }

private:
    MPI_Comm comm_;
    unsigned rank_, ranks_;
    std::unique_ptr<batch_exchange> exchange_;
    std::unique_ptr<shared_counter> tickets_; // freed (a collective) before exchange_, as every rank does
    std::unique_ptr<shared_rounds> shared_;   // freed (a collective) after the team, on every rank alike
    std::unique_ptr<shared_team> team_;       // freed (a collective) first, on every rank alike
    std::vector<std::byte> all_;              // gather_views' bytes by messages
    std::vector<std::size_t> sizes_;
    std::vector<std::span<const std::byte>> parts_;
};

} // namespace photon::mpi
