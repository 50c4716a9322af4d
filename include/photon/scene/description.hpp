#pragma once
/// \file
/// `scene_description`: a scene file as read, before it is turned into a traceable `scene<...>`.
/// Names are resolved (every object's material exists) and values are checked; each item keeps
/// the position of its block so that later stages (loading a mesh file, a scene type that lacks a
/// primitive kind) can still report `file:line:column`. Each object kind's description is defined
/// with its grammar (sphere_grammar.hpp, plane_grammar.hpp, mesh_grammar.hpp).
#include <photon/core/parse_error.hpp>
#include <photon/math/vec.hpp>
#include <photon/scene/camera.hpp>
#include <photon/scene/material.hpp>
#include <photon/scene/mesh_grammar.hpp>
#include <photon/scene/plane_grammar.hpp>
#include <photon/scene/sphere_grammar.hpp>

#include <cstddef>
#include <string>
#include <variant>
#include <vector>

namespace photon {

/// The geometry of an object block, one alternative per object kind.
using object_geometry = std::variant<sphere_description, plane_description, mesh_description>;

/// One named object of the scene: its geometry, the index of its material in
/// `scene_description::materials`, and where its block starts.
struct object_description {
    std::string name;
    std::string kind; ///< its block word: `block_grammar<G>::kind` of its geometry G
    std::size_t material = 0;
    text_position where;
    object_geometry geometry;
};

/// A whole scene file. Objects keep the order of the file.
struct scene_description {
    std::string file; ///< the label used in positions
    std::vector<camera> cameras;
    std::vector<light> lights;
    std::vector<material> materials;
    std::vector<object_description> objects;
    std::vector<std::string> warnings; ///< lenient mode: what was skipped, each `file:line:col: ...`
};

} // namespace photon
