#pragma once
/// \file
/// The `mesh` block: `mesh NAME { material M file PATH [scale S] [translate X Y Z]
/// [rotate X Y Z DEGREES] }` (the parser reads `material`, common to every object), added to the
/// scene reader the way any block kind is: a description type, its `block_grammar`, and a scene
/// grammar that lists it (`mesh_scene_grammar`, read by `parse_scene<mesh_scene_grammar>` and
/// `read_scene_file<mesh_scene_grammar>`). The core reader does not know the block: it reports it
/// as an unknown block kind at its position. Reading the block needs no OpenMesh; the mesh
/// extension's loader (photon/mesh/loader.hpp, `shape_loader<triangle_mesh<T>>`) opens the file
/// and places it.
#include <photon/math/vec.hpp>
#include <photon/scene/block_reader.hpp>
#include <photon/scene/description.hpp>

#include <filesystem>
#include <string>
#include <string_view>

namespace photon {

/// A mesh block as read. `file` is resolved against the scene file's folder (absolute paths stay
/// as they are).
struct mesh_description {
    std::string file;          ///< as written in the scene file
    std::string resolved_file; ///< the path to open
    double scale = 1.0;
    dvec3 translate{0.0};
    dvec3 rotate_axis{0.0, 1.0, 0.0};
    double rotate_degrees = 0.0; ///< applied in the order scale, rotate, translate
};

/// Reads `mesh` blocks; `file` is required.
template <>
struct block_grammar<mesh_description> {
    static constexpr std::string_view kind = "mesh";
    static constexpr std::string_view attributes = "file, scale, translate, rotate";
    mesh_description value;

    bool read(block_reader& in, const scene_token& attr) {
        const std::string_view a = attr.text;
        if (a == "file") {
            value.file = std::string(in.word(attr, "a file path").text);
            const std::filesystem::path p(value.file);
            value.resolved_file = p.is_absolute() ? value.file : (in.base_dir() / p).string();
        } else if (a == "scale") {
            value.scale = in.positive(attr);
        } else if (a == "translate") {
            value.translate = in.triple(attr);
        } else if (a == "rotate") {
            value.rotate_axis = in.direction(attr, "rotation axis", 4);
            value.rotate_degrees = in.number(attr, 4).value;
        } else {
            return false;
        }
        return true;
    }
    void finish(const block_reader&, const block& b) const {
        // A path token is never empty, so an empty `file` was not given.
        if (value.file.empty())
            block_reader::fail(b.where, "expected 'file PATH' in " + block_reader::describe(b));
    }
};

/// The block kinds of a program with meshes: the core reader's and `mesh`.
using mesh_scene_grammar = core_scene_grammar::with<mesh_description>;
/// What a reader with meshes returns.
using mesh_scene_description = mesh_scene_grammar::description;

} // namespace photon
