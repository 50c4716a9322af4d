// The main of photon-shoot-mpi and photon-render-mpi: the same program (its program_main, the
// same compiled code as the plain program's) on the ranks of an mpirun (mpi_cluster.hpp).
// PHOTON_MPI_ROUNDS=messages makes the rounds MPI messages even when the ranks share one machine
// (unset or `shared`: through shared memory there; process_group.hpp), and PHOTON_MPI_GRID=apart
// has each rank build SPPM's grid itself even then (unset or `together`: the ranks of one machine
// build it once, mpi/shared_team.hpp; with messages it is always apart), for comparison: the output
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
    const char* grid = std::getenv("PHOTON_MPI_GRID");
    const std::string_view built = grid ? grid : "together";
    if (built != "together" && built != "apart") {
        std::fprintf(stderr, "%s: PHOTON_MPI_GRID: expected together or apart, got '%s'\n", photon::examples::program_name,
                     grid);
        return 2;
    }
    photon::examples::mpi_cluster processes(mpi, photon::examples::program_name,
                                            how == "messages" ? photon::mpi::round_transport::messages
                                                              : photon::mpi::round_transport::automatic,
                                            built == "together");
    return photon::examples::program_main(argc, argv, processes);
}
