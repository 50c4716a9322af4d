#pragma once
/// \file
/// `photon::mpi::environment`: MPI for the life of a program. MPI_Init_thread asks for
/// MPI_THREAD_FUNNELED: our threads (parallel_for) never call MPI, only the main thread does, and
/// between its collectives. Conventions of photon/mpi/: rank 0 is the root (the only writer of
/// output); every collective is a "status round" (collective.hpp), so that a rank that failed
/// meets the others at their next collective instead of leaving them waiting.
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

namespace photon::mpi {

/// MPI_Init_thread at construction and MPI_Finalize at destruction (one a program). A rank that
/// leaves its scope by an exception, or ends in std::terminate, calls MPI_Abort: the last resort
/// (every failure the programs foresee goes through a status round instead), so that the others
/// are never left waiting for it.
class environment {
public:
    environment(int& argc, char**& argv) {
        int provided = 0;
        if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
            throw std::runtime_error("photon::mpi: MPI_Init_thread failed");
        // Errors come back as codes (checked in collective.hpp), not as a silent abort.
        MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
        std::set_terminate([] {
            std::fputs("photon::mpi: std::terminate; aborting every rank\n", stderr);
            MPI_Abort(MPI_COMM_WORLD, 1);
            std::abort();
        });
        MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
        MPI_Comm_size(MPI_COMM_WORLD, &size_);
        if (provided < MPI_THREAD_FUNNELED) {
            MPI_Finalize();
            throw std::runtime_error("photon::mpi: this MPI does not provide MPI_THREAD_FUNNELED");
        }
    }
    environment(const environment&) = delete;
    environment& operator=(const environment&) = delete;
    ~environment() {
        if (std::uncaught_exceptions() > 0) MPI_Abort(MPI_COMM_WORLD, 1);
        MPI_Finalize();
    }

    /// This process's rank in MPI_COMM_WORLD.
    [[nodiscard]] unsigned rank() const noexcept { return static_cast<unsigned>(rank_); }
    /// The number of ranks.
    [[nodiscard]] unsigned ranks() const noexcept { return static_cast<unsigned>(size_); }
    /// The communicator of every rank.
    [[nodiscard]] MPI_Comm world() const noexcept { return MPI_COMM_WORLD; }

private:
    int rank_ = 0;
    int size_ = 1;
};

} // namespace photon::mpi
