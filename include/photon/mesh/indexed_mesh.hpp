#pragma once
/// \file
/// `indexed_mesh`: vertices and triangles as index triples, what a mesh file holds once its
/// polygons are split into triangles. Counter-clockwise triangles face outward.
#include <photon/math/vec.hpp>

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace photon {

/// Vertices and index triangles, plus what the reader had to drop.
template <std::floating_point T>
struct indexed_mesh {
    std::vector<vec3<T>> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    /// Faces of the file that name fewer than three distinct vertices (degenerate by
    /// construction: the reader drops them before they become triangles).
    std::size_t dropped_faces = 0;
};

} // namespace photon
