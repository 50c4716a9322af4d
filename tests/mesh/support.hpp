#pragma once
// Helpers shared by the mesh tests: seeded random rays and the meshes they run on.
#include <photon/mesh/mesh.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace photon::test {

/// A uniform direction on the unit sphere.
template <std::floating_point T, class Rng>
vec3<T> random_direction(Rng& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double z = 2.0 * u(rng) - 1.0;
    const double phi = 2.0 * std::numbers::pi * u(rng);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return vec3<T>(dvec3(r * std::cos(phi), r * std::sin(phi), z));
}

/// A uniform point in the box.
template <std::floating_point T, class Rng>
vec3<T> random_point(Rng& rng, const aabb<T>& box) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    return box.lo + vec3<T>(dvec3(u(rng), u(rng), u(rng))) * (box.hi - box.lo);
}

/// An icosphere whose vertex radii vary between 0.7 and 1.3: closed, not convex, but star-shaped
/// about the origin, so that every point near the origin is inside.
inline indexed_mesh<double> bumpy_icosphere(int subdivisions) {
    auto m = make_icosphere<double>(subdivisions);
    for (auto& v : m.vertices)
        v *= 1.0 + 0.3 * std::sin(5.0 * v.x) * std::cos(4.0 * v.y + 1.0) * std::sin(3.0 * v.z + 2.0);
    return m;
}

/// `count` random triangles in the unit cube, overlapping each other: a triangle soup.
inline indexed_mesh<double> triangle_soup(std::size_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    indexed_mesh<double> m;
    for (std::size_t i = 0; i < count; ++i) {
        const dvec3 c(u(rng), u(rng), u(rng));
        const auto base = static_cast<std::uint32_t>(m.vertices.size());
        for (int k = 0; k < 3; ++k)
            m.vertices.push_back(c + 0.1 * dvec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
        m.triangles.push_back({base, base + 1, base + 2});
    }
    return m;
}

/// A mesh of Debian's libcgal-demo, or nothing (with a WARN) when it is not installed.
inline std::optional<indexed_mesh<double>> cgal_demo_mesh(const std::string& name) {
    const std::filesystem::path path = std::filesystem::path(PHOTON_CGAL_MESHES_DIR) / name;
    if (!std::filesystem::exists(path)) {
        WARN("skipped: " << path.string() << " is absent (install libcgal-demo and re-run cmake)");
        return std::nullopt;
    }
    return read_mesh_file(path);
}

/// Converts a double mesh to scalar T.
template <std::floating_point T>
indexed_mesh<T> as(const indexed_mesh<double>& m) {
    indexed_mesh<T> out;
    for (const auto& v : m.vertices) out.vertices.push_back(vec3<T>(v));
    out.triangles = m.triangles;
    out.dropped_faces = m.dropped_faces;
    return out;
}

/// A fresh folder of the temporary directory, named for `prefix` and the process, removed with it.
struct scratch_dir {
    std::filesystem::path dir;
    explicit scratch_dir(const std::string& prefix)
        : dir(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()))) {
        std::filesystem::create_directories(dir);
    }
    scratch_dir(const scratch_dir&) = delete;
    scratch_dir& operator=(const scratch_dir&) = delete;
    ~scratch_dir() { std::filesystem::remove_all(dir); }
    /// Writes `bytes` as the file `name` in it, byte for byte, and returns its path.
    std::filesystem::path write(const std::string& name, const std::string& bytes) const {
        std::ofstream(dir / name, std::ios::binary) << bytes;
        return dir / name;
    }
};

} // namespace photon::test
