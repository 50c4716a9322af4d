// The main of photon-shoot-mpi and photon-render-mpi: the same program (its program_main, the
// same compiled code as the plain program's) on the ranks of an mpirun (mpi_cluster.hpp).
// PHOTON_MPI_ROUNDS=messages makes the rounds MPI messages even when the ranks share one machine
// (unset or `shared`: through shared memory there; process_group.hpp), for comparison: the output
// is the same.
#include "cluster.hpp"
#include "mpi_cluster.hpp"

#include <photon/mpi/environment.hpp>
#include <photon/mpi/process_group.hpp>

#include <cstdio>
#include <cstdlib>
#include <string_view>

int main(int argc, char** argv) {
    const photon::mpi::environment mpi(argc, argv);
    const char* rounds = std::getenv("PHOTON_MPI_ROUNDS");
    const std::string_view how = rounds ? rounds : "shared";
    if (how != "shared" && how != "messages") {
        std::fprintf(stderr, "%s: PHOTON_MPI_ROUNDS: expected shared or messages, got '%s'\n", photon::examples::program_name,
                     rounds);
        return 2;
    }
    photon::examples::mpi_cluster processes(mpi, photon::examples::program_name,
                                            how == "messages" ? photon::mpi::round_transport::messages
                                                              : photon::mpi::round_transport::automatic);
    return photon::examples::program_main(argc, argv, processes);
}
