// The main of photon-shoot-mpi and photon-render-mpi: the same program (its program_main, the
// same compiled code as the plain program's) on the ranks of an mpirun (mpi_cluster.hpp).
#include "cluster.hpp"
#include "mpi_cluster.hpp"

#include <photon/mpi/environment.hpp>

int main(int argc, char** argv) {
    const photon::mpi::environment mpi(argc, argv);
    photon::examples::mpi_cluster processes(mpi, photon::examples::program_name);
    return photon::examples::program_main(argc, argv, processes);
}
