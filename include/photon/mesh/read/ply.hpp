#pragma once
/// \file
/// The PLY reader (ASCII, binary little- and big-endian). photon reads PLY itself rather than with
/// OpenMesh's reader, which reserves the header's counts before reading (a header claiming 10^12
/// vertices: std::bad_alloc), reads a binary file past its end as zeros, and ignores ASCII numbers
/// that do not parse; a check in front of it would have to read the whole file anyway.
///
/// The header (ply_header.hpp) is checked first. Then each element is read in the header's
/// order: `vertex` gives x, y, z (any scalar type, narrowed to float as OpenMesh did: PLY
/// `double` coordinates come back as floats); `face` gives `vertex_indices`, counted from 0,
/// checked against the header's vertex count (so faces may come before vertices); every other
/// property and element is read over and ignored. ASCII: one element instance a line, every
/// value a number of its type's kind. Binary: the values back to back; the file must end where
/// the last element does.
#include <photon/mesh/read/faces.hpp>
#include <photon/mesh/read/ply_header.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace photon::detail {

/// Reads binary PLY values from the data after the header, with byte offsets for errors.
class ply_binary_cursor {
public:
    ply_binary_cursor(std::string_view bytes, std::size_t at, byte_order order, std::string file)
        : bytes_(bytes), pos_(at), order_(order), file_(std::move(file)) {}

    /// A value of type t as a double (exact for every PLY type); `what()` names it if the file
    /// ends (called only then: no message is built for a good file).
    template <class What>
    double value(ply_type t, const What& what) {
        need(ply_size(t), what);
        const char* p = bytes_.data() + pos_;
        pos_ += ply_size(t);
        switch (t) {
        case ply_type::i8: return static_cast<signed char>(*p);
        case ply_type::u8: return static_cast<unsigned char>(*p);
        case ply_type::i16: return load_bytes<std::int16_t>(p, order_);
        case ply_type::u16: return load_bytes<std::uint16_t>(p, order_);
        case ply_type::i32: return load_bytes<std::int32_t>(p, order_);
        case ply_type::u32: return load_bytes<std::uint32_t>(p, order_);
        case ply_type::f32: return static_cast<double>(load_bytes<float>(p, order_));
        case ply_type::f64: return load_bytes<double>(p, order_);
        }
        return 0.0;
    }
    /// Throws unless `n` more bytes are there.
    template <class What>
    void need(std::uint64_t n, const What& what) const {
        if (n > bytes_.size() - pos_)
            throw mesh_read_error({file_, 0, 0}, "the file ends in " + what() + " (byte " +
                                                     std::to_string(pos_) + " of " +
                                                     std::to_string(bytes_.size()) +
                                                     "): truncated");
    }
    [[nodiscard]] std::size_t position() const noexcept { return pos_; }
    [[nodiscard]] std::size_t remaining() const noexcept { return bytes_.size() - pos_; }

private:
    std::string_view bytes_;
    std::size_t pos_;
    byte_order order_;
    std::string file_;
};

/// A coordinate value of type t as OpenMesh stored it: narrowed to float.
[[nodiscard]] inline float ply_coordinate(double v, ply_type t) noexcept {
    return t == ply_type::f32 ? static_cast<float>(v) // already a float: exact
                              : narrow_to_float(v);
}

/// Reads a PLY file's bytes into `out` (appending); throws `mesh_read_error` at the first problem.
inline void read_ply(std::string_view bytes, const std::string& file, indexed_mesh<double>& out) {
    const ply_header h = read_ply_header(bytes, file);
    std::uint64_t vertex_count = 0;
    for (const auto& e : h.elements)
        if (e.name == "vertex") vertex_count = e.count;
    const std::size_t base = out.vertices.size();
    out.vertices.resize(base + vertex_count); // justified by the header check
    face_builder builder(out);
    std::vector<std::uint32_t> face;
    const bool ascii = h.encoding == ply_header::format::ascii;
    mesh_text_reader text(bytes.substr(h.data_offset), file, '\0', h.data_line);
    ply_binary_cursor binary(bytes, h.data_offset,
                             h.encoding == ply_header::format::binary_big ? byte_order::big
                                                                          : byte_order::little,
                             file);
    mesh_token last; // the ASCII token last read, for errors

    for (const auto& e : h.elements) {
        const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
        const int xyz[3] = {ply_find(e, "x"), ply_find(e, "y"), ply_find(e, "z")};
        int indices = ply_find(e, "vertex_indices");
        if (indices < 0) indices = ply_find(e, "vertex_index");
        for (std::uint64_t i = 0; i < e.count; ++i) {
            // Names the instance, for messages only (built when one is thrown).
            const auto what = [&] {
                return e.name + " " + std::to_string(i + 1) + " of " + std::to_string(e.count);
            };
            // An error at the value last read: its line and column, or its byte.
            const auto fail = [&](const std::string& message, std::size_t size) {
                if (ascii) text.fail(last, what() + ": " + message);
                throw mesh_read_error({file, 0, 0},
                                      what() + " (byte " + std::to_string(binary.position() - size) +
                                          "): " + message);
            };
            if (ascii && !text.next_line())
                throw mesh_read_error(text.here(), "the file ends after " + std::to_string(i) +
                                                       " of the " +
                                                       count_of(e.count, e.name + " element",
                                                                e.name + " elements") +
                                                       " its header announces");
            float p[3] = {0, 0, 0};
            face.clear();
            for (std::size_t k = 0; k < e.properties.size(); ++k) {
                const ply_property& prop = e.properties[k];
                const int axis = !is_vertex ? -1
                                 : int(k) == xyz[0] ? 0
                                 : int(k) == xyz[1] ? 1
                                 : int(k) == xyz[2] ? 2
                                                    : -1;
                const bool corner_list = is_face && int(k) == indices;
                // One value (a scalar, or a list's length or item j) as a double, checked for
                // its kind; `item` < 0: the scalar, -1... see role().
                const auto read = [&](ply_type t, std::int64_t item) -> double {
                    if (!ascii) return binary.value(t, what);
                    const auto role = [&]() -> std::string {
                        if (!prop.list) return "property '" + prop.name + "'";
                        if (item < 0) return "the length of list '" + prop.name + "'";
                        return "item " + std::to_string(item + 1) + " of list '" + prop.name + "'";
                    };
                    last = text.token();
                    if (last.text.empty())
                        text.fail(last, "expected " + role() + " of " + what() +
                                            ", found the end of the line");
                    if (ply_integer(t)) {
                        const auto v = parse_integer(last.text);
                        if (!v) text.fail(last, "expected an integer (" + role() + " of " + what() +
                                                    "), found " + quoted(last.text));
                        return static_cast<double>(*v);
                    }
                    if (axis >= 0) // throws at a non-number or a non-finite float
                        return read_coordinate(text, last, t == ply_type::f32
                                                               ? coordinate_rounding::to_float
                                                               : coordinate_rounding::through_double);
                    const auto v = parse_double(last.text);
                    if (!v) text.fail(last, "expected a number (" + role() + " of " + what() +
                                                "), found " + quoted(last.text));
                    return *v;
                };
                if (!prop.list) {
                    const double v = read(prop.type, -1);
                    if (axis >= 0) {
                        const float c = ply_coordinate(v, prop.type);
                        if (!std::isfinite(c))
                            fail("the coordinate " + prop.name + " is not finite (or beyond a "
                                 "float's range)", ply_size(prop.type));
                        p[axis] = c;
                    }
                    continue;
                }
                const double n = read(prop.count, -1);
                if (n < 0)
                    fail("list '" + prop.name + "' has a negative length", ply_size(prop.count));
                const auto length = static_cast<std::uint64_t>(n);
                if (!ascii) binary.need(length * ply_size(prop.type), what);
                for (std::uint64_t j = 0; j < length; ++j) {
                    const double v = read(prop.type, static_cast<std::int64_t>(j));
                    if (!corner_list) continue;
                    if (v < 0 || v >= static_cast<double>(vertex_count))
                        fail("vertex index " + std::to_string(static_cast<std::int64_t>(v)) +
                                 " is out of range: the file has " + std::to_string(vertex_count) +
                                 " vertices" +
                                 (vertex_count ? " (0 to " + std::to_string(vertex_count - 1) + ")"
                                               : std::string()),
                             ply_size(prop.type));
                    face.push_back(static_cast<std::uint32_t>(base + static_cast<std::uint64_t>(v)));
                }
            }
            if (ascii && !text.line_done()) {
                const mesh_token extra = text.token();
                text.fail(extra, "expected the end of " + what() + "'s line (" +
                                     std::to_string(e.properties.size()) +
                                     " properties), found " + quoted(extra.text));
            }
            if (is_vertex) out.vertices[base + i] = dvec3(p[0], p[1], p[2]);
            if (is_face) builder.add(face);
        }
    }
    if (ascii) {
        if (text.next_line()) {
            const mesh_token t = text.token();
            text.fail(t, "expected the end of the file after the last element, found " +
                             quoted(t.text));
        }
    } else if (binary.remaining() != 0) {
        throw mesh_read_error({file, 0, 0}, std::to_string(binary.remaining()) +
                                                " bytes after the last element (from byte " +
                                                std::to_string(binary.position()) +
                                                "): the header's counts do not match the file");
    }
}

} // namespace photon::detail
