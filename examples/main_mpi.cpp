// The main of photon-shoot-mpi and photon-render-mpi: the same program (its program_main, the
// same compiled code as the plain program's) on the ranks of an mpirun (mpi_cluster.hpp).
// PHOTON_MPI_ROUNDS=messages makes the rounds MPI messages even when the ranks share one machine
// (unset or `shared`: through shared memory there; process_group.hpp), and PHOTON_MPI_GRID=apart
// has each rank send SPPM's visible points as camera parts and build the grid itself even then
// (unset or `together`: the ranks of one machine share the visible points and build the grid
// once, mpi/shared_team.hpp; with messages it is always apart), for comparison: the output
// is the same.
#include "cluster.hpp"
#include "mpi_cluster.hpp"

#include <photon/mpi/environment.hpp>
#include <photon/mpi/process_group.hpp>

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string_view>

namespace {

/// Environment variable `name`: `first` when unset; nothing, after saying so, when it is neither
/// `first` nor `second`.
std::optional<std::string_view> either(const char* name, std::string_view first, std::string_view second) {
    const char* value = std::getenv(name);
    const std::string_view v = value ? value : first;
    if (v == first || v == second) return v;
    std::fprintf(stderr, "%s: %s: expected %.*s or %.*s, got '%s'\n", photon::examples::program_name, name,
                 int(first.size()), first.data(), int(second.size()), second.data(), value);
    return std::nullopt;
}

} // namespace

int main(int argc, char** argv) {
    const photon::mpi::environment mpi(argc, argv);
    const auto rounds = either("PHOTON_MPI_ROUNDS", "shared", "messages");
    const auto grid = either("PHOTON_MPI_GRID", "together", "apart");
    if (!rounds || !grid) return 2;
    photon::examples::mpi_cluster processes(mpi, photon::examples::program_name,
                                            *rounds == "messages" ? photon::mpi::round_transport::messages
                                                                  : photon::mpi::round_transport::automatic,
                                            *grid == "together");
    return photon::examples::program_main(argc, argv, processes);
}
