#pragma once
/// \file
/// `photon::ticket_rounds`: rounds of work items handed out to processes as they come free, from
/// one counter they share (an MPI window's, an atomic in a test) that is never reset. Drawing
/// returns the counter's value and adds 1, so each value (a ticket) goes to one process once.
/// A round of n items is the tickets [base, base + n); a process that draws a ticket past them is
/// done for the round (its closing ticket: it draws no more in that round). So each of the P
/// processes draws exactly one closing ticket a round, and the next round's base is base + n + P:
/// every process works it out alone, with no collective to reset the counter. Two rounds' tickets
/// never mix as long as no process draws for a round before every process has drawn its closing
/// ticket of the one before (the callers' collective at the end of each round sees to it). A
/// ticket outside [base, base + n + P) means some process broke that rule: `std::logic_error`.
/// Users: SPPM's photon batches (render/sppm_shard.hpp) and a shared photon pass's chunks
/// (trace/batch_sharing.hpp).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace photon {

/// One process's view of the rounds (see the file comment).
class ticket_rounds {
public:
    /// Rounds shared by `processes` processes (0 means 1). `item` and `round` name the work in
    /// the error message ("<item> ticket T outside this <round>'s [B, E)").
    ticket_rounds(unsigned processes, const char* item, const char* round) noexcept
        : processes_(processes == 0 ? 1 : processes), item_(item), round_(round) {}

    /// The item of this round's `items` that ticket `t` gives this process, or `items` when `t`
    /// is its closing ticket (the round then ends for it, and the next begins).
    [[nodiscard]] std::size_t item(std::uint64_t t, std::size_t items) {
        if (t < base_ || t - base_ >= std::uint64_t(items) + processes_)
            throw std::logic_error(std::string(item_) + " ticket " + std::to_string(t) + " outside this " + round_ +
                                   "'s [" + std::to_string(base_) + ", " +
                                   std::to_string(base_ + items + processes_) + ")");
        if (t - base_ < items) return std::size_t(t - base_);
        base_ += std::uint64_t(items) + processes_;
        return items;
    }

    /// The first ticket of the current round.
    [[nodiscard]] std::uint64_t base() const noexcept { return base_; }

private:
    std::uint64_t processes_;
    const char* item_;
    const char* round_;
    std::uint64_t base_ = 0;
};

} // namespace photon
