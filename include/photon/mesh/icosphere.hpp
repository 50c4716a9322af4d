#pragma once
/// \file
/// Icospheres: an icosahedron whose faces are split `subdivisions` times into four, every new
/// vertex pushed out onto the sphere. 20 * 4^s triangles, 10 * 4^s + 2 vertices, closed, faces
/// counter-clockwise seen from outside. Every vertex lies on the sphere (up to rounding); the
/// faces lie inside it, so the mesh's volume approaches the sphere's from below.
#include <photon/mesh/indexed_mesh.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

namespace photon {

/// The icosphere of the given centre and radius after `subdivisions` refinements.
template <std::floating_point T = double>
[[nodiscard]] indexed_mesh<T> make_icosphere(int subdivisions, const vec3<T>& center = vec3<T>(0),
                                             T radius = T(1)) {
    // Unit-sphere vertices in double, scaled at the end.
    const double g = (1.0 + std::sqrt(5.0)) / 2.0; // the golden ratio
    std::vector<dvec3> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                            {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                            {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    for (auto& p : v) p = glm::normalize(p);
    std::vector<std::array<std::uint32_t, 3>> f = {
        {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
        const auto middle = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            const auto [it, inserted] = midpoint.try_emplace(key, 0u);
            if (inserted) {
                v.push_back(glm::normalize(v[a] + v[b]));
                it->second = static_cast<std::uint32_t>(v.size() - 1);
            }
            return it->second;
        };
        std::vector<std::array<std::uint32_t, 3>> next;
        next.reserve(4 * f.size());
        for (const auto& t : f) {
            const std::uint32_t ab = middle(t[0], t[1]), bc = middle(t[1], t[2]),
                                ca = middle(t[2], t[0]);
            next.push_back({t[0], ab, ca});
            next.push_back({t[1], bc, ab});
            next.push_back({t[2], ca, bc});
            next.push_back({ab, bc, ca});
        }
        f = std::move(next);
    }
    indexed_mesh<T> out;
    out.vertices.reserve(v.size());
    for (const auto& p : v) out.vertices.push_back(center + radius * vec3<T>(p));
    out.triangles = std::move(f);
    return out;
}

} // namespace photon
