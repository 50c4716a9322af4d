// mesh-bench and mesh-accuracy without Embree (CMake did not find Embree 3): no second column.
#include "mesh_bench_side.hpp"

std::unique_ptr<bench::mesh_side> bench::make_embree_side(const photon::mesh&, bool, bool) {
    return nullptr;
}
