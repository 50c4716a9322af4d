#pragma once
/// \file
/// The OBJ reader (Wavefront, ASCII). photon reads OBJ itself rather than with OpenMesh's reader,
/// which skips a `v` line whose numbers do not parse (so every later index names the wrong
/// vertex, silently), reads a face corner that is not a number as the corner before, and opens
/// whatever file `mtllib` names (a FIFO or /dev/zero: a hang) for materials photon has no use for.
///
/// What is read: `v x y z [w] [r g b]` (the optional numbers ignored) and `f` with corners
/// `v`, `v/vt`, `v/vt/vn` or `v//vn`: indices count from 1, negative ones back from the last
/// vertex before the face; a face may name a vertex defined after it (OpenMesh reads the
/// vertices in a first pass, and so do we). Texture and normal indices must be integers and are
/// ignored; every other statement (vt, vn, g, o, s, usemtl, mtllib, l, ...) is skipped. Repeated
/// corners of a face are removed first, as OpenMesh did. Coordinates are parsed as doubles and
/// narrowed to float, as OpenMesh's reader did. '#' starts a comment.
#include <photon/mesh/read/faces.hpp>
#include <photon/mesh/read/text.hpp>

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace photon::detail {

/// Reads an OBJ file's text into `out` (appending); throws `mesh_read_error` at the first problem.
inline void read_obj(std::string_view text, const std::string& file, indexed_mesh<double>& out) {
    // Pass 1: the number of vertices, so that faces can be checked as they come.
    std::uint64_t total = 0;
    {
        mesh_text_reader in(text, file, '#');
        while (in.next_line())
            if (in.token().text == "v") ++total;
    }
    if (total > UINT32_MAX)
        throw mesh_read_error({file, 0, 0}, "more than 2^32 - 1 vertices");
    const std::size_t base = out.vertices.size();
    // One per `v` line, at most one per 8 bytes ("v 0 0 0\n"): what the file's size justifies.
    out.vertices.reserve(base + std::min<std::uint64_t>(total, text.size() / 8 + 1));

    mesh_text_reader in(text, file, '#');
    face_builder builder(out);
    std::vector<std::uint32_t> face;
    std::uint64_t seen = 0; // vertices before the current line, for negative indices
    while (in.next_line()) {
        const mesh_token key = in.token();
        if (key.text == "v") {
            const double x = read_coordinate(in, in.token(), coordinate_rounding::through_double);
            const double y = read_coordinate(in, in.token(), coordinate_rounding::through_double);
            const double z = read_coordinate(in, in.token(), coordinate_rounding::through_double);
            skip_numbers(in, "w or a colour");
            out.vertices.emplace_back(x, y, z);
            ++seen;
        } else if (key.text == "f") {
            face.clear();
            while (!in.line_done()) {
                const mesh_token corner = in.token();
                const std::string_view c = corner.text;
                const auto slash = c.find('/');
                const std::string_view v = c.substr(0, slash);
                // The texture and normal parts: empty or integers, at most two.
                if (slash != std::string_view::npos) {
                    const std::string_view rest = c.substr(slash + 1);
                    const auto slash2 = rest.find('/');
                    const std::string_view vt = rest.substr(0, slash2);
                    const std::string_view vn =
                        slash2 == std::string_view::npos ? std::string_view() : rest.substr(slash2 + 1);
                    if ((!vt.empty() && !parse_integer(vt)) || (!vn.empty() && !parse_integer(vn)) ||
                        vn.find('/') != std::string_view::npos)
                        in.fail(corner, "expected a face corner (v, v/vt, v/vt/vn or v//vn), found " +
                                            quoted(c));
                }
                const auto i = parse_integer(v);
                if (!i)
                    in.fail(corner, "expected a face corner (v, v/vt, v/vt/vn or v//vn), found " +
                                        quoted(c));
                if (*i == 0) in.fail(corner, "vertex index 0: OBJ counts vertices from 1");
                if (*i > 0 && static_cast<std::uint64_t>(*i) > total)
                    in.fail(corner, "vertex index " + std::to_string(*i) +
                                        " is out of range: the file has " + std::to_string(total) +
                                        " vertices (1 to " + std::to_string(total) + ")");
                if (*i < 0 && static_cast<std::uint64_t>(-*i) > seen)
                    in.fail(corner, "vertex index " + std::to_string(*i) + " is out of range: " +
                                        std::to_string(seen) + " vertices come before this face");
                const std::uint64_t index = *i > 0 ? static_cast<std::uint64_t>(*i - 1)
                                                   : seen - static_cast<std::uint64_t>(-*i);
                face.push_back(static_cast<std::uint32_t>(base + index));
            }
            builder.add_unique(face);
        }
        // Anything else is a statement photon does not use.
    }
}

} // namespace photon::detail
