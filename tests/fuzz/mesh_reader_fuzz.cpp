// libFuzzer target for the mesh-file readers (OFF, OBJ, PLY ASCII and binary, STL ASCII and
// binary): read_mesh on arbitrary bytes, then the mesh build (BVH) and one ray on whatever reads.
// The first byte picks the format (its value mod 4: '0' OFF, '1' OBJ, '2' PLY, '3' STL), the rest
// is the file. It must never crash, hang, leak or allocate beyond libFuzzer's -rss_limit_mb /
// -malloc_limit_mb (an allocation the file's size cannot justify); mesh_read_error is the
// expected failure, and any other exception is a bug (it escapes and libFuzzer reports it).
// Built by tests/fuzz/run with clang++-14 -fsanitize=fuzzer,address,undefined.
#include <photon/mesh/io.hpp>
#include <photon/mesh/triangle_mesh.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    constexpr photon::mesh_format formats[] = {photon::mesh_format::off, photon::mesh_format::obj,
                                               photon::mesh_format::ply, photon::mesh_format::stl};
    const photon::mesh_format format = formats[data[0] % 4];
    const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        const auto m = photon::read_mesh(bytes, format, "<fuzz>");
        // What a reader returns is a well-formed mesh: indices in range, finite coordinates.
        for (const auto& t : m.triangles)
            for (const auto i : t)
                if (i >= m.vertices.size()) __builtin_trap();
        for (const auto& v : m.vertices)
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) __builtin_trap();
        if (!m.triangles.empty()) {
            const photon::triangle_mesh<double> mesh(m);
            if (mesh.size() > 0) {
                const auto box = mesh.bounds();
                const photon::dvec3 centre = 0.5 * (box.lo + box.hi);
                const auto h = mesh.closest_hit(
                    photon::ray_t(centre + photon::dvec3(0.25, 0.5, 1.0), photon::dvec3(-0.25, -0.5, -1.0)),
                    0.0, std::numeric_limits<double>::infinity());
                volatile bool hit = h.has_value();
                (void)hit;
            }
        }
    } catch (const photon::mesh_read_error& e) {
        volatile std::size_t n = std::string_view(e.what()).size();
        (void)n;
    }
    return 0;
}
