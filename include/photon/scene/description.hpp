#pragma once
/// \file
/// `scene_description`: a scene file as read, before it is turned into a traceable `scene<...>`.
/// Names are resolved (every object's material exists) and values are checked; each item keeps
/// the position of its block so that later stages (loading a mesh file, a scene type that lacks a
/// primitive kind) can still report `file:line:column`.
#include <photon/core/parse_error.hpp>
#include <photon/math/vec.hpp>
#include <photon/scene/camera.hpp>
#include <photon/scene/material.hpp>

#include <cstddef>
#include <string>
#include <variant>
#include <vector>

namespace photon {

/// `sphere NAME { material M center X Y Z radius R }`; unset center is the origin, radius 1.
struct sphere_description {
    dvec3 center{0.0};
    double radius = 1.0;
};

/// `plane NAME { material M normal X Y Z point X Y Z }`; the normal is stored as written (not
/// normalised, never zero); unset normal is +y, unset point the origin.
struct plane_description {
    dvec3 normal{0.0, 1.0, 0.0};
    dvec3 point{0.0};
};

/// `mesh NAME { material M file PATH [scale S] [translate X Y Z] [rotate X Y Z DEGREES] }`.
/// `file` is resolved against the scene file's folder (absolute paths stay as they are); the core
/// only records it: `photon/mesh/` reads it.
struct mesh_description {
    std::string file;          ///< as written in the scene file
    std::string resolved_file; ///< the path to open
    double scale = 1.0;
    dvec3 translate{0.0};
    dvec3 rotate_axis{0.0, 1.0, 0.0};
    double rotate_degrees = 0.0; ///< applied in the order scale, rotate, translate
};

/// One named object of the scene: its geometry, the index of its material in
/// `scene_description::materials`, and where its block starts.
struct object_description {
    std::string name;
    std::string kind; ///< "sphere", "plane" or "mesh"
    std::size_t material = 0;
    text_position where;
    std::variant<sphere_description, plane_description, mesh_description> geometry;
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
