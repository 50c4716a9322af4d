// The main of photon-shoot and photon-render: the program (its program_main) on this process
// alone. Linked with the program's own library; never with MPI.
#include "cluster.hpp"

int main(int argc, char** argv) {
    photon::examples::local_cluster processes(photon::examples::program_name);
    return photon::examples::program_main(argc, argv, processes);
}
