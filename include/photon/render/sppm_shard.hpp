#pragma once
/// \file
/// One SPPM iteration shared by R processes, through a neutral exchange (render/sppm.hpp,
/// "Sharded"; rendering-notes, "Past one machine"). The transport is the caller's: MPI ranks
/// (photon/mpi/sppm_exchange.hpp), threads in a test. Conventions:
/// - an `sppm_exchange` knows this process's share and has one collective, `all_gather(mine)`:
///   every process passes its bytes and gets every process's bytes back, in rank order (as
///   vectors, or a span of them that stays valid until the exchange's next call); every
///   process calls it the same number of times in the same order (a failure is the exchange's to
///   propagate: it throws on every process, never hangs one);
/// - an exchange may also hand out the photon batches, `claim_batch(B)` (an
///   `sppm_claiming_exchange`, as `ticketed_exchange` over a shared counter does): each process
///   then traces batches as it comes free instead of its fixed share, and a process slowed down
///   by its machine takes fewer; the merge is in batch order either way, so the bits are the same;
/// - `iterate_sharded` is two rounds: the camera parts, then the photon parts (only the photons'
///   with a `grid_team`: the visible points are then written into memory the processes share);
///   every process then holds the one-process state of the pixels it owns (its camera rows; the
///   bits of `iterate()` on one process, any thread counts), and reads the visible points and
///   radii of all;
/// - `gather_state` is one round (before an image is written): every process then holds every
///   pixel's one-process state;
/// - `any_stops` is one round of a byte a process: so that all stop after the same iteration
///   (Ctrl-C reaches the ranks of an mpirun at different moments).
#include <photon/core/ticket_rounds.hpp>
#include <photon/render/sppm.hpp>
#include <photon/render/sppm_wire.hpp>

#include <chrono>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace photon {

/// What `iterate_sharded` needs of a transport (see the file comment).
template <class E>
concept sppm_exchange = requires(E& e, const E& ce, std::span<const std::byte> mine) {
    { ce.share() } -> std::same_as<sppm_share>;
    requires std::convertible_to<decltype(e.all_gather(mine)), sppm_parts> ||
                 std::convertible_to<decltype(e.all_gather(mine)), std::span<const std::vector<std::byte>>>;
};

/// An exchange that also hands out each iteration's photon batches (see the file comment):
/// `claim_batch(B)` returns the next batch this process is to trace, or B when none is left.
template <class E>
concept sppm_claiming_exchange = sppm_exchange<E> && requires(E& e, std::size_t batches) {
    { e.claim_batch(batches) } -> std::same_as<std::size_t>;
};

/// The batches of every iteration handed out from one counter the processes share (an MPI
/// window's, an atomic in a test): `ticket_rounds` (core/ticket_rounds.hpp) with an iteration a
/// round, its B batches the items and `take()` the draw. A process that draws a ticket past the
/// batches is done for the iteration (`sppm_renderer::trace_photons(share, claim)` makes no call
/// after it), and no process claims for iteration i + 1 before the photon round of iteration i,
/// which no process passes before every process has drawn its closing ticket; so each iteration's
/// base is the last one's + B + R, and a ticket outside it is a `std::logic_error`.
template <class Take>
class sppm_batch_tickets {
public:
    /// Tickets shared by `processes` processes, drawn with `take`.
    sppm_batch_tickets(unsigned processes, Take take)
        : rounds_(processes, "sppm: batch", "iteration"), take_(std::move(take)) {}

    /// The next batch of this iteration's `batches` for this process, or `batches` when none is
    /// left (this process's closing ticket: it draws no more this iteration).
    [[nodiscard]] std::size_t operator()(std::size_t batches) { return rounds_.item(take_(), batches); }
    /// The first ticket of the current iteration.
    [[nodiscard]] std::uint64_t base() const noexcept { return rounds_.base(); }

private:
    ticket_rounds rounds_;
    Take take_;
};

/// An `sppm_exchange` over an all-gather `gather`, in one of two shapes:
/// - concatenating, `gather(mine, all, sizes)` (all: every process's bytes concatenated in rank
///   order; sizes: each one's count), the shape of `batch_sharing::all_gather` and
///   `mpi::process_group::all_gather`. Its buffers are kept from one call to the next: a round
///   allocates nothing once the first rounds have grown them (fresh megabyte-sized parts each round
///   cost ~1.7 ms a round in page faults on this machine, more than the all-gather itself;
///   docs/performance.md), and the parts it returns are views into the gathered bytes (copying
///   them out took a rank ~0.6 ms a photon round of 2 x 1.3 MB);
/// - viewing, `gather(mine)` returning the parts (`sppm_parts`, valid until its next call), as
///   `mpi::process_group::gather_views` does: the parts are then where the gather left them (in
///   memory the ranks share, when they run on one machine), and the exchange passes them on.
template <class Gather>
class concatenating_exchange {
public:
    /// This process's `share`, its bytes through `gather`.
    concatenating_exchange(sppm_share share, Gather gather) : share_(share), gather_(std::move(gather)) {}

    /// This process's place.
    [[nodiscard]] sppm_share share() const noexcept { return share_; }

    /// Collective: every process's bytes, in rank order, as views (into the gathered buffer, or
    /// where a viewing gather left them; valid until the next call: no part is copied).
    [[nodiscard]] sppm_parts all_gather(std::span<const std::byte> mine) {
        if constexpr (std::is_invocable_r_v<sppm_parts, Gather&, std::span<const std::byte>>) {
            return gather_(mine);
        } else {
            return concatenated(mine);
        }
    }

private:
    sppm_parts concatenated(std::span<const std::byte> mine) {
        gather_(mine, all_, sizes_);
        parts_.resize(sizes_.size());
        std::size_t at = 0;
        for (std::size_t r = 0; r < sizes_.size(); ++r) {
            if (sizes_[r] > all_.size() - at) throw std::runtime_error("sppm: the gathered sizes exceed the bytes");
            parts_[r] = std::span<const std::byte>(all_.data() + at, sizes_[r]);
            at += sizes_[r];
        }
        return parts_;
    }

    sppm_share share_;
    Gather gather_;
    std::vector<std::byte> all_;
    std::vector<std::size_t> sizes_;
    std::vector<std::span<const std::byte>> parts_;
};

/// A `concatenating_exchange` that also hands out the photon batches, by `sppm_batch_tickets` over
/// `take` (the shared counter: every process's `take` draws from the same one); an
/// `sppm_claiming_exchange`.
template <class Gather, class Take>
class ticketed_exchange : public concatenating_exchange<Gather> {
public:
    /// This process's `share`, its bytes through `gather`, its batches through `take`.
    ticketed_exchange(sppm_share share, Gather gather, Take take)
        : concatenating_exchange<Gather>(share, std::move(gather)), tickets_(share.ranks, std::move(take)) {}

    /// The next batch for this process of an iteration's `batches` (`batches`: none left).
    [[nodiscard]] std::size_t claim_batch(std::size_t batches) { return tickets_(batches); }

private:
    sppm_batch_tickets<Take> tickets_;
};

/// The bytes one process sent in one sharded iteration.
struct sppm_sent {
    std::size_t camera = 0;  ///< its rows' visible points and radii (0 with a team: written into its memory)
    std::size_t photons = 0; ///< its batches' splats, by owner
    double camera_wait = 0.0;  ///< seconds in the camera round (waiting for the slowest process included; none with a team)
    double photon_wait = 0.0;  ///< seconds in the photon round
    std::size_t traced = 0;    ///< photons it traced (its batches: a fixed share, or those handed out)

    /// Adds another iteration's figures (a run's totals).
    sppm_sent& operator+=(const sppm_sent& o) noexcept {
        camera += o.camera;
        photons += o.photons;
        traced += o.traced;
        camera_wait += o.camera_wait;
        photon_wait += o.photon_wait;
        return *this;
    }
};

/// One SPPM iteration of `r` shared through `e` (see the file comment); collective. With a
/// `team` (processes that share memory, team.rank() each one's rank), each process writes its
/// visible points into the team's memory instead of a camera part, and the processes build the
/// iteration's hash grid there together, once, instead of each its own
/// (`sppm_renderer::trace_camera(share, team)`, `take_camera(team)`): one round, the photons'.
template <class Renderer, class E>
sppm_sent iterate_sharded(Renderer& r, E& e, grid_team* team = nullptr) {
    static_assert(sppm_exchange<E>, "photon::iterate_sharded: E must satisfy photon::sppm_exchange");
    const sppm_share s = e.share();
    sppm_sent sent;
    // One round: this process's part out, every process's parts in, the bytes sent and the wait.
    const auto round = [&](const std::vector<std::byte>& mine, std::size_t& bytes, double& wait) {
        bytes = mine.size();
        const auto t0 = std::chrono::steady_clock::now();
        auto parts = e.all_gather(mine);
        wait = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return parts;
    };
    if (team) { // the visible points written where every process reads them: no camera round
        r.trace_camera(s, *team);
        r.take_camera(*team);
    } else {
        r.take_camera(round(r.trace_camera(s), sent.camera, sent.camera_wait));
    }
    if constexpr (sppm_claiming_exchange<E>)
        r.take_photons(round(r.trace_photons(s, [&e](std::size_t batches) { return e.claim_batch(batches); }), sent.photons,
                             sent.photon_wait));
    else
        r.take_photons(round(r.trace_photons(s), sent.photons, sent.photon_wait));
    sent.traced = r.photons_traced();
    return sent;
}

/// Collective: after it every process holds every pixel's state (Ld, tau, r, N), the one-process
/// state, so `image()`, `radii()`, `counts()` are one process's; returns the bytes this process sent.
template <class Renderer, class E>
std::size_t gather_state(Renderer& r, E& e) {
    static_assert(sppm_exchange<E>, "photon::gather_state: E must satisfy photon::sppm_exchange");
    const std::vector<std::byte> mine = r.own_state();
    r.take_state(e.all_gather(mine));
    return mine.size();
}

/// Collective: true on every process when any process passes `mine` = true.
template <class E>
[[nodiscard]] bool any_stops(E& e, bool mine) {
    static_assert(sppm_exchange<E>, "photon::any_stops: E must satisfy photon::sppm_exchange");
    const std::byte flag{static_cast<unsigned char>(mine ? 1 : 0)};
    for (const auto& part : e.all_gather(std::span(&flag, 1)))
        for (const std::byte b : part)
            if (b != std::byte{0}) return true;
    return false;
}

} // namespace photon
