#pragma once
/// \file
/// `mesh` blocks of scene files (their grammar: photon/mesh/grammar.hpp, read by
/// `read_scene_file<mesh_scene_grammar>`): `shape_loader<triangle_mesh<T>>` reads the block's
/// file, places it (scale, rotate, translate), and builds the mesh, so that
/// `make_scene<scene<sphere, plane, mesh>>(description)` loads meshes. Errors are `parse_error`s
/// at the block: a missing or unreadable file, a file without faces, a mesh whose faces are all
/// degenerate, a zero rotation axis. Skipped degenerate faces are counted in a warning that the
/// mesh keeps (`triangle_mesh::warnings()`, all of a scene's through `mesh_warnings(scene)`).
#include <photon/mesh/grammar.hpp>
#include <photon/mesh/io.hpp>
#include <photon/mesh/transform.hpp>
#include <photon/mesh/triangle_mesh.hpp>
#include <photon/scene/build.hpp>

#include <concepts>
#include <string>
#include <vector>

namespace photon {

/// Meshes come from `mesh` blocks.
template <std::floating_point T>
struct shape_loader<triangle_mesh<T>> {
    using description = mesh_description; ///< read by block_grammar<mesh_description>
    static constexpr std::string_view kind = block_grammar<description>::kind;

    static triangle_mesh<T> load(const description& g, const object_header& d) {
        const std::string& path = g.resolved_file.empty() ? g.file : g.resolved_file;
        const std::string who = "mesh '" + d.name + "': ";
        if (g.rotate_degrees != 0.0 && glm::dot(g.rotate_axis, g.rotate_axis) == 0.0)
            throw parse_error(d.where, who + "the rotation axis is zero");
        indexed_mesh<double> file;
        try {
            file = read_mesh_file(path);
        } catch (const mesh_read_error& e) {
            throw parse_error(d.where, who + e.what());
        }
        if (file.triangles.empty())
            throw parse_error(d.where, who + "mesh file '" + path + "' has no faces");

        const mesh_transform placement{g.scale, g.rotate_axis, g.rotate_degrees, g.translate};
        indexed_mesh<T> placed;
        placed.dropped_faces = file.dropped_faces;
        placed.triangles = std::move(file.triangles);
        placed.vertices.reserve(file.vertices.size());
        for (const auto& v : file.vertices) placed.vertices.push_back(vec3<T>(placement(v)));
        if (placement.mirrors())
            for (auto& t : placed.triangles) std::swap(t[1], t[2]); // keep faces facing out

        triangle_mesh<T> mesh(placed);
        const mesh_report& r = mesh.report();
        const std::size_t skipped = r.dropped_faces + r.degenerate_triangles;
        if (mesh.size() == 0)
            throw parse_error(d.where, who + "every face of '" + path + "' is degenerate (" +
                                           std::to_string(skipped) + " skipped)");
        std::vector<std::string> warnings;
        const std::string at = to_string(d.where) + ": warning: " + who;
        if (skipped > 0)
            warnings.push_back(at + "skipped " + std::to_string(skipped) + " degenerate face" +
                               (skipped == 1 ? "" : "s") + " of '" + path + "'");
        if (r.flipped)
            warnings.push_back(at + "'" + path +
                               "' is closed but inside out; its faces were reversed");
        mesh.set_warnings(std::move(warnings));
        return mesh;
    }
};

/// Every warning of every mesh of a scene, in object order.
template <class Scene>
[[nodiscard]] std::vector<std::string> mesh_warnings(const Scene& scene) {
    std::vector<std::string> out;
    scene.for_each_object([&](const auto& shape, std::uint32_t) {
        // Every shape that keeps warnings: triangle_mesh, and the backends that wrap it (embree_mesh).
        if constexpr (requires { { shape.warnings() } -> std::convertible_to<const std::vector<std::string>&>; })
            out.insert(out.end(), shape.warnings().begin(), shape.warnings().end());
    });
    return out;
}

} // namespace photon
