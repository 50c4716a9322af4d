#pragma once
/// \file
/// The STL reader (ASCII and binary). photon reads STL itself rather than with OpenMesh's reader:
/// its ASCII reader takes any line containing "outer" as a triangle and the three lines after it
/// as corners whatever their first word, and ignores numbers that do not parse (a word reads as
/// 0 or a stale value), so a broken file loads as a wrong mesh; and a truncated binary file is
/// read as ASCII (it picks binary only when the size matches) and comes back empty, unexplained.
///
/// Which kind, as OpenMesh decides: binary when the file is exactly 84 + 50 n bytes, n the count
/// at bytes 80-83 (little-endian); otherwise ASCII if its first word is `solid`; otherwise an
/// error that names the size the count asks for (a truncated binary file). A binary file whose
/// 80-byte header starts with "solid" (some exporters write that) and that is truncated is told
/// apart from ASCII by its NUL bytes.
///
/// ASCII: `solid [name]`, then facets `facet [normal nx ny nz]` / `outer loop` / three
/// `vertex x y z` / `endloop` / `endfacet`, then `endsolid [name]` (more solids may follow);
/// keywords in any case, one a line; the normal is ignored (photon's normals are geometric).
/// Binary: the 80-byte header, the count, and per triangle 12 little-endian floats (normal, three
/// corners) and 2 attribute bytes. STL stores every corner of every triangle: corners at the same
/// float position become one vertex, by OpenMesh's comparison (coordinates within FLT_MIN are
/// equal), numbered in order of first appearance, so that a closed STL mesh is closed here too.
/// A triangle two of whose corners merge is dropped (and counted).
#include <photon/mesh/read/binary.hpp>
#include <photon/mesh/read/faces.hpp>
#include <photon/mesh/read/text.hpp>

#include <array>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <map>
#include <string>
#include <string_view>

namespace photon::detail {

/// Merges STL corners into vertices, as OpenMesh's STL reader does.
class stl_vertex_merger {
public:
    explicit stl_vertex_merger(indexed_mesh<double>& out) : out_(out), builder_(out) {}

    /// Adds a triangle given by its three corners (finite floats).
    void add(const std::array<std::array<float, 3>, 3>& corners) {
        std::array<std::uint32_t, 3> t{};
        for (std::size_t k = 0; k < 3; ++k) {
            const auto [it, added] =
                map_.try_emplace(corners[k], static_cast<std::uint32_t>(out_.vertices.size()));
            if (added) out_.vertices.emplace_back(corners[k][0], corners[k][1], corners[k][2]);
            t[k] = it->second;
        }
        if (t[0] == t[1] || t[0] == t[2] || t[1] == t[2]) {
            builder_.drop();
            return;
        }
        builder_.add(t);
    }

private:
    /// OpenMesh's CmpVec: lexicographic, coordinates within FLT_MIN compare equal.
    struct within_flt_min {
        bool operator()(const std::array<float, 3>& a, const std::array<float, 3>& b) const noexcept {
            constexpr float eps = FLT_MIN;
            if (std::fabs(a[0] - b[0]) <= eps) {
                if (std::fabs(a[1] - b[1]) <= eps) return a[2] < b[2] - eps;
                return a[1] < b[1] - eps;
            }
            return a[0] < b[0] - eps;
        }
    };
    indexed_mesh<double>& out_;
    face_builder builder_;
    std::map<std::array<float, 3>, std::uint32_t, within_flt_min> map_;
};

/// True if `word` is `keyword` in any case.
[[nodiscard]] inline bool keyword_is(std::string_view word, std::string_view keyword) noexcept {
    if (word.size() != keyword.size()) return false;
    for (std::size_t i = 0; i < word.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(word[i])) != keyword[i]) return false;
    return true;
}

/// Reads an ASCII STL file's text into `out`.
inline void read_stl_ascii(std::string_view text, const std::string& file,
                           indexed_mesh<double>& out) {
    mesh_text_reader in(text, file, '\0');
    stl_vertex_merger merger(out);
    // Moves to the next line and expects `keyword` as its first word, then the end of the line
    // unless `rest` says what may follow (and is skipped).
    const auto expect = [&](std::string_view keyword, std::string_view after,
                            bool rest_allowed) -> mesh_token {
        if (!in.next_line())
            throw mesh_read_error(in.here(), "the file ends " + std::string(after) +
                                                 " (expected '" + std::string(keyword) + "')");
        const mesh_token t = in.token();
        if (!keyword_is(t.text, keyword))
            in.fail(t, "expected '" + std::string(keyword) + "', found " + quoted(t.text));
        if (keyword == "outer") {
            const mesh_token loop = in.token();
            if (!keyword_is(loop.text, "loop"))
                in.fail(loop, "expected 'loop' after 'outer', found " + quoted(loop.text));
            rest_allowed = false;
        }
        if (rest_allowed) {
            (void)in.rest_of_line();
        } else if (!in.line_done()) {
            const mesh_token extra = in.token();
            in.fail(extra, "expected the end of the line after '" + std::string(keyword) +
                               "', found " + quoted(extra.text));
        }
        return t;
    };
    expect("solid", "before it starts", true);
    std::uint64_t facets = 0;
    while (true) {
        const std::string after = "after " + count_of(facets, "facet", "facets");
        if (!in.next_line())
            throw mesh_read_error(in.here(), "the file ends " + after +
                                                 " (expected 'facet' or 'endsolid')");
        const mesh_token t = in.token();
        if (keyword_is(t.text, "endsolid")) {
            (void)in.rest_of_line();
            if (!in.next_line()) return;
            const mesh_token next = in.token();
            if (!keyword_is(next.text, "solid"))
                in.fail(next, "expected 'solid' or the end of the file after 'endsolid', found " +
                                  quoted(next.text));
            (void)in.rest_of_line();
            continue;
        }
        if (!keyword_is(t.text, "facet"))
            in.fail(t, "expected 'facet' or 'endsolid', found " + quoted(t.text));
        (void)in.rest_of_line(); // the normal: ignored
        const std::string in_facet = "in facet " + std::to_string(facets + 1);
        expect("outer", in_facet, false); // "outer loop"
        std::array<std::array<float, 3>, 3> corners{};
        for (auto& c : corners) {
            const mesh_token v = [&] {
                if (!in.next_line())
                    throw mesh_read_error(in.here(), "the file ends " + in_facet +
                                                         " (expected 'vertex')");
                return in.token();
            }();
            if (!keyword_is(v.text, "vertex"))
                in.fail(v, "expected 'vertex', found " + quoted(v.text));
            for (auto& x : c)
                x = static_cast<float>(read_coordinate(in, in.token(), coordinate_rounding::to_float));
            if (!in.line_done()) {
                const mesh_token extra = in.token();
                in.fail(extra, "expected the end of the line after a vertex's three coordinates, "
                               "found " + quoted(extra.text));
            }
        }
        expect("endloop", in_facet, false);
        expect("endfacet", in_facet, false);
        merger.add(corners);
        ++facets;
    }
}

/// Reads a binary STL file's bytes (already known to be 84 + 50 n long) into `out`.
inline void read_stl_binary(std::string_view bytes, const std::string& file,
                            indexed_mesh<double>& out) {
    const auto n = load_bytes<std::uint32_t>(bytes.data() + 80, byte_order::little);
    stl_vertex_merger merger(out);
    out.vertices.reserve(std::size_t(n) / 2 + 3); // a closed mesh has about n / 2 vertices
    for (std::uint32_t i = 0; i < n; ++i) {
        const char* p = bytes.data() + 84 + 50 * std::size_t(i);
        std::array<std::array<float, 3>, 3> corners{};
        for (std::size_t k = 0; k < 3; ++k)
            for (std::size_t a = 0; a < 3; ++a) {
                const std::size_t offset = 84 + 50 * std::size_t(i) + 12 + 12 * k + 4 * a;
                const float x = load_bytes<float>(p + 12 + 12 * k + 4 * a, byte_order::little);
                if (!std::isfinite(x))
                    throw mesh_read_error({file, 0, 0}, "triangle " + std::to_string(i + 1) +
                                                            " of " + std::to_string(n) +
                                                            " (byte " + std::to_string(offset) +
                                                            "): a non-finite coordinate");
                corners[k][a] = x;
            }
        merger.add(corners);
    }
}

/// Reads an STL file's bytes into `out`, ASCII or binary as its size says.
inline void read_stl(std::string_view bytes, const std::string& file, indexed_mesh<double>& out) {
    const std::size_t size = bytes.size();
    if (size >= 84) {
        const auto n = load_bytes<std::uint32_t>(bytes.data() + 80, byte_order::little);
        if (size == 84 + 50 * std::uint64_t(n)) return read_stl_binary(bytes, file, out);
    }
    const auto binary_size_error = [&] {
        const auto n = load_bytes<std::uint32_t>(bytes.data() + 80, byte_order::little);
        return mesh_read_error({file, 0, 0},
                               "a binary STL file whose header announces " +
                                   count_of(n, "triangle", "triangles") + " (84 + 50 * " + std::to_string(n) + " = " +
                                   std::to_string(84 + 50 * std::uint64_t(n)) +
                                   " bytes), but the file has " + std::to_string(size) +
                                   " bytes (truncated, or not an STL file)");
    };
    mesh_text_reader probe(bytes, file, '\0');
    const bool solid = probe.next_line() && keyword_is(probe.token().text, "solid");
    if (!solid) {
        if (size < 84)
            throw mesh_read_error({file, 0, 0},
                                  "neither an ASCII STL file (its first word is not 'solid') nor "
                                  "a binary one (" + std::to_string(size) +
                                      " bytes, less than the 84 of a binary header)");
        throw binary_size_error();
    }
    try {
        read_stl_ascii(bytes, file, out);
    } catch (const mesh_read_error&) {
        if (size >= 84 && bytes.find('\0') != std::string_view::npos) throw binary_size_error();
        throw;
    }
}

} // namespace photon::detail
