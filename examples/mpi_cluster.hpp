#pragma once
// The ranks of an mpirun as a `cluster` (cluster.hpp): photon/mpi/process_group.hpp behind the
// programs' interface. Only rank 0 prints to stdout (the others' stdout goes to /dev/null: the
// counts they would print are the same); every rank prints a failure to stderr, naming the rank
// that failed, and exits with its status.
#include <photon/mpi/environment.hpp>
#include <photon/mpi/process_group.hpp>

#include "cluster.hpp"

#include <cstdio>
#include <string>

namespace photon::examples {

/// MPI ranks (see the file comment).
class mpi_cluster final : public cluster {
public:
    /// `grid_together`: SPPM's visible points and grid shared by the ranks when they share memory (`team`).
    mpi_cluster(const mpi::environment& env, std::string program,
                mpi::round_transport transport = mpi::round_transport::automatic, bool grid_together = true)
        : group_(env, transport), program_(std::move(program)), grid_together_(grid_together) {
        if (!group_.root()) (void)std::freopen("/dev/null", "w", stdout);
    }
    [[nodiscard]] unsigned rank() const noexcept override { return group_.rank(); }
    [[nodiscard]] unsigned ranks() const noexcept override { return group_.ranks(); }
    [[nodiscard]] batch_sharing* sharing(unsigned threads) override { return &group_.sharing(threads); }
    void check() override { group_.check(); }
    [[nodiscard]] int fail(int code, const std::string& message) override {
        try {
            group_.fail(code, message);
        } catch (const sharing_failure& e) {
            return failed(e);
        }
    }
    [[nodiscard]] int failed(const sharing_failure& e) override {
        std::fprintf(stderr, "%s: rank %u of %u stops: %s\n", program_.c_str(), group_.rank(), group_.ranks(), e.what());
        return e.code == 0 ? 1 : e.code;
    }
    void start_tickets() override { (void)group_.tickets(); }
    [[nodiscard]] std::uint64_t take_ticket() override { return group_.tickets().take(); }
    [[nodiscard]] std::span<const std::span<const std::byte>> gather_views(std::span<const std::byte> mine) override {
        return group_.gather_views(mine);
    }
    [[nodiscard]] grid_team* team() noexcept override { return grid_together_ ? group_.team() : nullptr; }
    [[nodiscard]] std::pair<int, int> rows(int height) const noexcept override { return group_.rows(height); }
    void gather_rows(film& f) override { group_.gather_rows(f); }
    void root_writes(const std::function<void()>& write) override { group_.root_writes(write); }
    /// The MPI side (the exchange's byte counts).
    [[nodiscard]] const mpi::process_group& group() const noexcept { return group_; }

private:
    mpi::process_group group_;
    std::string program_;
    bool grid_together_;
};

} // namespace photon::examples
