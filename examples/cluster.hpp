#pragma once
// The processes an example program runs on: this one alone (`local_cluster`), or the ranks of an
// mpirun (`mpi_cluster`, mpi_cluster.hpp, in the programs built with photon::mpi). The program's
// code is the same, compiled once: its `program_main` takes a `cluster&`, and two mains give it
// one, main_local.cpp (photon-shoot, photon-render: no MPI) and main_mpi.cpp (photon-shoot-mpi,
// photon-render-mpi). The cluster says who traces what, who writes, and how a failure is told.
// Every method but rank/ranks/root/rows is a collective under MPI: call them on every rank, in
// the same order; a failure goes through `fail` (this rank's) or `failed` (another rank's).
#include <photon/render/film.hpp>
#include <photon/render/hash_grid.hpp>
#include <photon/trace/batch_sharing.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace photon::examples {

/// The processes of a program run (see the file comment).
class cluster {
public:
    virtual ~cluster() = default;
    /// This process's rank (0: the root, the only writer).
    [[nodiscard]] virtual unsigned rank() const noexcept = 0;
    /// How many processes.
    [[nodiscard]] virtual unsigned ranks() const noexcept = 0;
    [[nodiscard]] bool root() const noexcept { return rank() == 0; }
    /// Collective: the photon passes' sharing (null for one process); `threads`: this rank's.
    [[nodiscard]] virtual batch_sharing* sharing(unsigned threads) = 0;
    /// Collective: throws `sharing_failure` everywhere when some process failed.
    virtual void check() = 0;
    /// This process failed with exit status `code`: prints `message`, tells the others; returns the
    /// exit status (the lowest failed rank's).
    [[nodiscard]] virtual int fail(int code, const std::string& message) = 0;
    /// Another process's failure reached this one: prints it; returns the exit status.
    [[nodiscard]] virtual int failed(const sharing_failure& e) = 0;
    /// Collective: makes the ticket counter every process draws from (`take_ticket`).
    virtual void start_tickets() = 0;
    /// The shared counter's value, which this call adds 1 to (each value to one process, once):
    /// SPPM's photon batches handed out as the processes come free. After `start_tickets`.
    [[nodiscard]] virtual std::uint64_t take_ticket() = 0;
    /// Collective: every process's bytes in rank order, to every process, as views valid until
    /// the next call (under MPI: in memory the ranks share, when they run on one machine).
    [[nodiscard]] virtual std::span<const std::span<const std::byte>> gather_views(std::span<const std::byte> mine) = 0;
    /// The processes as a `grid_team` when they share memory (SPPM's visible points written where
    /// all read them, and its grid built once, together), else null.
    [[nodiscard]] virtual grid_team* team() noexcept = 0;
    /// This process's rows of a film `height` high: (first, count).
    [[nodiscard]] virtual std::pair<int, int> rows(int height) const noexcept = 0;
    /// Collective: the root's film gets every process's rows.
    virtual void gather_rows(film& f) = 0;
    /// Collective: when all succeeded so far, `write()` at the root alone; then all return.
    virtual void root_writes(const std::function<void()>& write) = 0;
};

/// The program's own main (photon_shoot.cpp, photon_render.cpp), on `processes`.
int program_main(int argc, char** argv, cluster& processes);
/// The program's name, for its messages.
extern const char* const program_name;

/// One process: no sharing, every row, writes itself.
class local_cluster final : public cluster {
public:
    explicit local_cluster(std::string program) : program_(std::move(program)) {}
    [[nodiscard]] unsigned rank() const noexcept override { return 0; }
    [[nodiscard]] unsigned ranks() const noexcept override { return 1; }
    [[nodiscard]] batch_sharing* sharing(unsigned) override { return nullptr; }
    void check() override {}
    [[nodiscard]] int fail(int code, const std::string& message) override {
        std::fprintf(stderr, "%s: %s\n", program_.c_str(), message.c_str());
        return code;
    }
    [[nodiscard]] int failed(const sharing_failure& e) override { return fail(e.code, e.what()); }
    void start_tickets() override { tickets_ = 0; }
    [[nodiscard]] std::uint64_t take_ticket() override { return tickets_++; }
    [[nodiscard]] std::span<const std::span<const std::byte>> gather_views(std::span<const std::byte> mine) override {
        bytes_.assign(mine.begin(), mine.end()); // a copy: `mine` may not outlive the views
        part_ = bytes_;
        return {&part_, 1};
    }
    [[nodiscard]] grid_team* team() noexcept override { return nullptr; } // one process: its own grid
    [[nodiscard]] std::pair<int, int> rows(int height) const noexcept override { return {0, height}; }
    void gather_rows(film&) override {}
    void root_writes(const std::function<void()>& write) override { write(); }

private:
    std::string program_;
    std::uint64_t tickets_ = 0;
    std::vector<std::byte> bytes_;
    std::span<const std::byte> part_;
};

} // namespace photon::examples
