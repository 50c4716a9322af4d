#pragma once
/// \file
/// The OFF reader (Geomview's Object File Format, ASCII). photon reads OFF itself rather than with
/// OpenMesh's reader, which trusts the header: it reserves the header's counts before reading
/// (10^12 vertices: std::bad_alloc), and ignores a failed `>>` (a `nan` coordinate stops the
/// stream, and every later number reads as 0 or stale: "faces name vertices the file does not
/// have"), so a check in front of it would have to be a whole reader anyway.
///
/// What is read: a first word `OFF`, `COFF`, `NOFF`, `CNOFF`, `STOFF`... (`[ST][C][N]OFF`, the
/// headers OpenMesh reads), the counts `vertices faces [edges]` (on the header's line or the next),
/// one vertex a line (x y z, then any numbers: normal, colour, texture coordinates, ignored), one
/// face a line (n, n vertex indices counted from 0, then any numbers: a colour, ignored), and
/// nothing after the last face. '#' starts a comment. Coordinates are rounded once to float, as
/// OpenMesh's reader (`istream >> float`) did. The 4D/nD and binary variants are refused by name.
#include <photon/mesh/read/faces.hpp>
#include <photon/mesh/read/text.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace photon::detail {

/// Reads an OFF file from its counts on (`first` is the vertex count's token) to its end.
inline void read_off_counts(mesh_text_reader& in, const mesh_token& first,
                            indexed_mesh<double>& out) {
    const auto vertices = parse_count(first.text);
    if (!vertices)
        in.fail(first, "expected the vertex count, found " + quoted(first.text));
    const mesh_token ft = in.token();
    if (ft.text.empty()) in.fail(ft, "expected the face count, found the end of the line");
    const auto faces = parse_count(ft.text);
    if (!faces) in.fail(ft, "expected the face count, found " + quoted(ft.text));
    if (!in.line_done()) {
        const mesh_token et = in.token();
        if (!parse_count(et.text)) in.fail(et, "expected the edge count, found " + quoted(et.text));
        if (!in.line_done()) {
            const mesh_token extra = in.token();
            in.fail(extra, "expected the end of the line after the three counts, found " +
                               quoted(extra.text));
        }
    }
    // Before anything is allocated: a vertex line takes at least 6 bytes ("0 0 0\n"), a face line
    // at least 2 ("0\n"), the last line perhaps without its '\n'.
    const std::uint64_t room = in.remaining() + 1;
    if (*vertices > room / 6 || *faces > room / 2 || 6 * *vertices + 2 * *faces > room + 1)
        in.fail(first, "the header announces " + count_of(*vertices, "vertex", "vertices") +
                           " and " + count_of(*faces, "face", "faces") + ", more than the " +
                           std::to_string(in.remaining()) + " bytes after it can hold");
    if (*vertices > UINT32_MAX)
        in.fail(first, "more than 2^32 - 1 vertices");
    out.vertices.reserve(out.vertices.size() + *vertices);
    out.triangles.reserve(out.triangles.size() + *faces);

    for (std::uint64_t i = 0; i < *vertices; ++i) {
        if (!in.next_line())
            throw mesh_read_error(in.here(), "the file ends after " + std::to_string(i) + " of the " +
                                                 count_of(*vertices, "vertex", "vertices") +
                                                 " its header announces");
        const double x = read_coordinate(in, in.token(), coordinate_rounding::to_float);
        const double y = read_coordinate(in, in.token(), coordinate_rounding::to_float);
        const double z = read_coordinate(in, in.token(), coordinate_rounding::to_float);
        skip_numbers(in, "a normal, colour or texture coordinate");
        out.vertices.emplace_back(x, y, z);
    }
    face_builder builder(out);
    std::vector<std::uint32_t> face;
    for (std::uint64_t i = 0; i < *faces; ++i) {
        if (!in.next_line())
            throw mesh_read_error(in.here(), "the file ends after " + std::to_string(i) + " of the " +
                                                 count_of(*faces, "face", "faces") +
                                                 " its header announces");
        const mesh_token nt = in.token();
        const auto n = parse_count(nt.text);
        if (!n) in.fail(nt, "expected the face's vertex count, found " + quoted(nt.text));
        face.clear();
        for (std::uint64_t k = 0; k < *n; ++k) {
            const mesh_token t = in.token();
            if (t.text.empty())
                in.fail(t, "the face announces " + count_of(*n, "vertex", "vertices") +
                               ", but its line ends after " + std::to_string(k));
            face.push_back(read_vertex_index(in, t, *vertices, 0));
        }
        skip_numbers(in, "a colour");
        builder.add(face);
    }
    if (in.next_line()) {
        const mesh_token t = in.token();
        in.fail(t, "expected the end of the file after the " + count_of(*faces, "face", "faces") +
                       " the header announces, found " + quoted(t.text));
    }
}

/// Reads an OFF file's text into `out` (appending); throws `mesh_read_error` at the first problem.
inline void read_off(std::string_view text, const std::string& file, indexed_mesh<double>& out) {
    mesh_text_reader in(text, file, '#');
    if (!in.next_line()) throw mesh_read_error({file, 0, 0}, "the file is empty (expected 'OFF')");
    const mesh_token head = in.token();
    std::string_view h = head.text;
    if (h.starts_with("ST")) h.remove_prefix(2);
    if (h.starts_with("C")) h.remove_prefix(1);
    if (h.starts_with("N")) h.remove_prefix(1);
    if (h == "4OFF" || h == "nOFF" || h == "4nOFF")
        in.fail(head, "'" + std::string(head.text) +
                          "' (vertices of more than three coordinates) is not supported");
    if (h != "OFF")
        in.fail(head, "expected 'OFF' (or COFF, NOFF, STOFF...) as the first word, found " +
                          quoted(head.text));
    if (!in.line_done()) {
        // Counts may follow on the header's line; "BINARY" may not.
        const mesh_token t = in.token();
        if (t.text == "BINARY") in.fail(t, "binary OFF is not supported (write it as ASCII OFF)");
        return read_off_counts(in, t, out);
    }
    if (!in.next_line())
        throw mesh_read_error(in.here(), "expected the vertex, face and edge counts, found the end "
                                         "of the file");
    return read_off_counts(in, in.token(), out);
}

} // namespace photon::detail
