#pragma once
/// \file
/// `batch_sharing`: the neutral hook through which several processes (MPI ranks, or simulated ones
/// in a test) share a keyed photon pass. The core knows nothing of how bytes travel: it only asks
/// which process it is, how many there are, and for one collective, `all_gather`.
///
/// Contract (every process of the group, in the same order):
/// - `emit_photons` cuts each keyed batch into its chunks of consecutive indices, and each chunk
///   is traced by one process:
///   - in a group that `hands_out_chunks()` (MPI ranks), each process claims chunks one after
///     another as it comes free, by tickets from a counter the processes share (`take_ticket`,
///     `claim_chunk`; core/ticket_rounds.hpp, a batch a round), so a process slowed down by
///     anything (its core, the serial work of its last take) traces fewer and nobody waits long
///     for it at the batch's collective;
///   - otherwise process r of R traces a contiguous range of the batch's C chunks, in rank order:
///     [C r / R, C (r + 1) / R) for the first batch of a light, then ranges in proportion to each
///     process's speed in the last batch, which each sends with its outcomes (shared_batch.hpp,
///     `split_batch`: every process computes the same ranges);
/// - it then calls `all_gather` once a batch with the list of its chunks and their outcomes and
///   records as bytes, and gets every process's bytes back in rank order; every process puts each
///   chunk back in its place (refusing a chunk that two processes or none traced), so every
///   process runs the same take loop over the same outcomes in index order, reaches the same stop
///   and has the same records and `pass_stats`, whoever traced which chunk;
/// - a process whose tracing threw passes a non-empty `failure` instead: `all_gather` then throws
///   `sharing_failure` on every process, the failed one too (it has told the others: it must not
///   report its failure again in another collective);
/// - `workers()` is the same number on every process: batch sizes are chosen from it, never from
///   a process's own thread count (a batch size changes nothing but speed, but all must agree);
/// - with `keep_records_at_root(true)` (set alike on every process, before a pass; for a program
///   whose process 0 alone uses the records, as photon-shoot writes from rank 0) `all_gather`
///   carries only the outcomes, and a second collective, `gather_to_root`, brings the records of
///   processes 1.. to process 0 alone: every process still reaches the same stop with the same
///   `pass_stats`, process 0 has every record, and the others' passes hand over no records (they
///   neither receive, copy nor keep the records they would not use).
#include <photon/core/ticket_rounds.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace photon {

/// What `batch_sharing::all_gather` throws when some process of the group failed: the message of
/// the lowest-ranked failed process, and its rank.
struct sharing_failure : std::runtime_error {
    sharing_failure(unsigned failed_rank, const std::string& message, int exit_code = 1)
        : std::runtime_error("rank " + std::to_string(failed_rank) + ": " + message), rank(failed_rank),
          code(exit_code) {}
    unsigned rank; ///< the lowest rank that failed
    int code;      ///< the exit status it asked for
};

/// A group of processes sharing keyed photon passes (see the file comment).
class batch_sharing {
public:
    virtual ~batch_sharing() = default;
    /// This process's rank, 0 <= rank() < ranks().
    [[nodiscard]] virtual unsigned rank() const noexcept = 0;
    /// The number of processes (at least 1).
    [[nodiscard]] virtual unsigned ranks() const noexcept = 0;
    /// Threads of all processes together (the same number on every process; at least 1).
    [[nodiscard]] virtual unsigned workers() const noexcept = 0;
    /// Collective: every process passes its bytes (or, when `failure` is not empty, its failure);
    /// `all` receives every process's bytes concatenated in rank order and `sizes` their sizes.
    /// Throws `sharing_failure` on every process when any process failed.
    virtual void all_gather(std::span<const std::byte> mine, std::string_view failure, std::vector<std::byte>& all,
                            std::vector<std::size_t>& sizes) = 0;
    /// Collective, after an `all_gather` that succeeded on every process: process 0 receives every
    /// process's bytes concatenated in rank order (`all`, `sizes`); the others' `all` is unspecified.
    /// By default an `all_gather` (a group that cannot send to one process only).
    virtual void gather_to_root(std::span<const std::byte> mine, std::vector<std::byte>& all,
                                std::vector<std::size_t>& sizes) {
        all_gather(mine, {}, all, sizes);
    }

    /// Whether only process 0 receives the records (see the file comment); false by default.
    [[nodiscard]] bool records_at_root_only() const noexcept { return root_only_; }
    /// Sets it (on every process alike, between passes).
    void keep_records_at_root(bool on) noexcept { root_only_ = on; }

    /// Whether the processes claim each batch's chunks as they come free (`claim_chunk`) rather
    /// than trace the speed split (see the file comment); the same on every process. False by
    /// default.
    [[nodiscard]] virtual bool hands_out_chunks() const noexcept { return false; }
    /// The counter every process of the group draws from: its value, which this call adds 1 to
    /// (atomically with every other process's draw). Only called when `hands_out_chunks()`.
    [[nodiscard]] virtual std::uint64_t take_ticket() {
        throw std::logic_error("photon::batch_sharing: this group hands out no chunks");
    }
    /// The next chunk of this batch's `chunks` for this process, or `chunks` when none is left
    /// (its closing ticket: it claims no more in this batch). Every process calls it until it gets
    /// `chunks`, in every batch (core/ticket_rounds.hpp).
    [[nodiscard]] std::size_t claim_chunk(std::size_t chunks) {
        if (!chunk_rounds_) chunk_rounds_.emplace(ranks(), "photon::emit_photons: chunk", "batch");
        return chunk_rounds_->item(take_ticket(), chunks);
    }

private:
    bool root_only_ = false;
    std::optional<ticket_rounds> chunk_rounds_;
};

/// The first chunk of process `rank` when `chunks` chunks are shared by `ranks` processes
/// (process r takes [share_begin(r), share_begin(r + 1))).
[[nodiscard]] constexpr std::size_t share_begin(std::size_t chunks, unsigned rank, unsigned ranks) noexcept {
    // chunks * rank / ranks without overflow for any chunk count a batch can have (< 2^40).
    return static_cast<std::size_t>((static_cast<unsigned long long>(chunks) * rank) / ranks);
}

/// `items` cut into `ranks` contiguous ranges in rank order, in proportion to each process's speed
/// last time (process r did done[r] items in seconds[r]): process r takes [bounds[r], bounds[r + 1]).
/// The even split of `share_begin` when no speed is known (done or seconds not of size `ranks`, or
/// no process with done > 0 and seconds > 0 giving a finite speed); a process of unknown speed gets the mean of the
/// others', and every speed is kept within [mean / 4, 4 mean], so one odd measurement cannot starve
/// a process. A pure function of its arguments: processes that received the same numbers compute
/// the same ranges.
[[nodiscard]] inline std::vector<std::size_t> speed_split(std::size_t items, unsigned ranks, std::span<const std::size_t> done,
                                                          std::span<const double> seconds) {
    ranks = std::max(1u, ranks);
    std::vector<std::size_t> bounds(std::size_t(ranks) + 1, items);
    std::vector<double> speed(ranks, 0.0);
    double sum = 0;
    unsigned known = 0;
    for (unsigned r = 0; r < ranks && done.size() == ranks && seconds.size() == ranks; ++r)
        if (done[r] > 0 && seconds[r] > 0 && std::isfinite(double(done[r]) / seconds[r])) { // not a subnormal's infinity
            speed[r] = double(done[r]) / seconds[r];
            sum += speed[r];
            ++known;
        }
    if (known == 0) {
        for (unsigned r = 0; r < ranks; ++r) bounds[r] = share_begin(items, r, ranks);
        return bounds;
    }
    const double mean = sum / known;
    sum = 0;
    for (unsigned r = 0; r < ranks; ++r) {
        if (speed[r] <= 0) speed[r] = mean;
        speed[r] = std::clamp(speed[r], mean / 4, mean * 4);
        sum += speed[r];
    }
    double before = 0;
    for (unsigned r = 0; r < ranks; ++r) {
        bounds[r] = std::min(items, static_cast<std::size_t>(std::llround(double(items) * before / sum)));
        if (r > 0) bounds[r] = std::max(bounds[r], bounds[r - 1]);
        before += speed[r];
    }
    bounds[0] = 0;
    return bounds;
}

} // namespace photon
