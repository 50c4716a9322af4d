#pragma once
/// \file
/// `photon::mpi::batch_exchange`: the `batch_sharing` of MPI ranks (trace/batch_sharing.hpp). The
/// ranks claim each batch's chunks as they come free, by tickets from a `shared_counter` at rank 0
/// (a draw is ~0.4-1 us here, a chunk of 512 photons ~50-100 us of tracing; where the MPI serves
/// a draw only when rank 0 enters MPI, shared_counter.hpp, a draw waits at most for rank 0's
/// current chunk or its take between batches); then each
/// batch's bytes go to every rank (allgather: every rank then has every record, so every rank can
/// build the same photon maps), or, with `keep_records_at_root(true)` (photon-shoot, which writes
/// from rank 0), the outcomes to every rank and the records to rank 0 only (a gather). It counts the bytes
/// it sent, the batches and the time spent in the exchanges, for the scaling figures.
#include <photon/mpi/collective.hpp>
#include <photon/mpi/environment.hpp>
#include <photon/mpi/shared_counter.hpp>
#include <photon/trace/batch_sharing.hpp>

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace photon::mpi {

/// The ranks of `comm` sharing photon passes; `threads` is this rank's thread count (the
/// constructor is a collective: it adds up every rank's).
class batch_exchange final : public batch_sharing {
public:
    batch_exchange(MPI_Comm comm, unsigned threads) : comm_(comm) {
        int rank = 0, ranks = 1;
        MPI_Comm_rank(comm, &rank);
        MPI_Comm_size(comm, &ranks);
        rank_ = unsigned(rank);
        ranks_ = unsigned(ranks);
        // The workers every rank agrees on, in a status round (so a failed rank is met here too).
        const std::uint32_t mine = threads == 0 ? 1 : threads;
        std::vector<std::byte> all;
        std::vector<std::size_t> sizes;
        status_round(comm, 0, std::as_bytes(std::span(&mine, 1)), all, sizes);
        std::uint64_t sum = 0;
        for (std::size_t r = 0; r < sizes.size(); ++r) {
            std::uint32_t t = 0;
            std::memcpy(&t, all.data() + 4 * r, 4);
            sum += t;
        }
        workers_ = static_cast<unsigned>(std::min<std::uint64_t>(sum, 1u << 20));
        counter_ = std::make_unique<shared_counter>(comm); // a collective too, after the round
    }

    [[nodiscard]] unsigned rank() const noexcept override { return rank_; }
    [[nodiscard]] unsigned ranks() const noexcept override { return ranks_; }
    [[nodiscard]] unsigned workers() const noexcept override { return workers_; }
    [[nodiscard]] bool hands_out_chunks() const noexcept override { return hand_out_; }
    /// Whether the ranks claim chunks as they come free (true, the default) or trace the speed
    /// split (false: for comparison, as mpi-bench measures them); set alike on every rank,
    /// between passes.
    void hand_out_chunks(bool on) noexcept { hand_out_ = on; }
    [[nodiscard]] std::uint64_t take_ticket() override {
        const auto start = std::chrono::steady_clock::now();
        const std::uint64_t t = counter_->take();
        drawing_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        ++draws_;
        return t;
    }

    void all_gather(std::span<const std::byte> mine, std::string_view failure, std::vector<std::byte>& all,
                    std::vector<std::size_t>& sizes) override {
        if (!failure.empty()) fail(comm_, 1, failure);
        sent_ += mine.size();
        ++rounds_;
        const auto start = std::chrono::steady_clock::now();
        status_round(comm_, 0, mine, all, sizes);
        waited_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    void gather_to_root(std::span<const std::byte> mine, std::vector<std::byte>& all,
                        std::vector<std::size_t>& sizes) override {
        sent_ += mine.size();
        const auto start = std::chrono::steady_clock::now();
        status_round(comm_, 0, mine, all, sizes, destination::root);
        waited_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    /// Bytes this rank has sent in batches so far.
    [[nodiscard]] std::uint64_t bytes_sent() const noexcept { return sent_; }
    /// Batches exchanged so far.
    [[nodiscard]] std::uint64_t rounds() const noexcept { return rounds_; }
    /// Wall-clock seconds spent in the exchanges so far (waiting for the other ranks included).
    [[nodiscard]] double seconds_in_exchange() const noexcept { return waited_; }
    /// Tickets drawn so far, and the wall-clock seconds spent drawing them.
    [[nodiscard]] std::uint64_t draws() const noexcept { return draws_; }
    [[nodiscard]] double seconds_drawing() const noexcept { return drawing_; }

private:
    MPI_Comm comm_;
    unsigned rank_ = 0, ranks_ = 1, workers_ = 1;
    std::uint64_t sent_ = 0, rounds_ = 0;
    bool hand_out_ = true;
    double waited_ = 0, drawing_ = 0;
    std::uint64_t draws_ = 0;
    std::unique_ptr<shared_counter> counter_; // freed (a collective) with the exchange, on every rank
};

} // namespace photon::mpi
