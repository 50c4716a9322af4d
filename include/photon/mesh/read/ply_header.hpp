#pragma once
/// \file
/// The header of a PLY file (Turk's polygon file format): `ply`, `format ascii|binary_little_endian|
/// binary_big_endian 1.0`, `comment` and `obj_info` lines, `element NAME COUNT` each followed by
/// its `property TYPE NAME` and `property list COUNT_TYPE TYPE NAME` lines, `end_header`. Types:
/// char/int8, uchar/uint8, short/int16, ushort/uint16, int/int32, uint/uint32, float/float32,
/// double/float64. The header is checked whole before any element is read: `vertex` needs
/// scalar x, y and z; `face` needs an integer list `vertex_indices` (or `vertex_index`); every
/// element a property; and the counts must fit in the bytes after the header (each instance
/// takes at least its scalars' and list counts' sizes in binary, two bytes a property in ASCII),
/// so that nothing is reserved that the file's own size cannot justify.
#include <photon/mesh/read/binary.hpp>
#include <photon/mesh/read/text.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace photon::detail {

/// A PLY scalar type.
enum class ply_type { i8, u8, i16, u16, i32, u32, f32, f64 };

/// Size in bytes of a PLY scalar type.
[[nodiscard]] constexpr std::size_t ply_size(ply_type t) noexcept {
    switch (t) {
    case ply_type::i8: case ply_type::u8: return 1;
    case ply_type::i16: case ply_type::u16: return 2;
    case ply_type::i32: case ply_type::u32: case ply_type::f32: return 4;
    case ply_type::f64: return 8;
    }
    return 0;
}

/// True for the integer types.
[[nodiscard]] constexpr bool ply_integer(ply_type t) noexcept {
    return t != ply_type::f32 && t != ply_type::f64;
}

/// One property of an element: a scalar, or a list (`count` its length's type).
struct ply_property {
    std::string name;
    bool list = false;
    ply_type count = ply_type::u8;
    ply_type type = ply_type::f32;
};

/// One element: its name, instance count and properties, and its header line.
struct ply_element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<ply_property> properties;
    int line = 0;
};

/// What the header says.
struct ply_header {
    enum class format { ascii, binary_little, binary_big } encoding = format::ascii;
    std::vector<ply_element> elements;
    std::size_t data_offset = 0; ///< first byte after the header's `end_header` line
    int data_line = 0;           ///< the line the ASCII data starts on
};

/// Reads a PLY type name; nullopt if it is not one.
[[nodiscard]] inline std::optional<ply_type> ply_type_named(std::string_view s) noexcept {
    if (s == "char" || s == "int8") return ply_type::i8;
    if (s == "uchar" || s == "uint8") return ply_type::u8;
    if (s == "short" || s == "int16") return ply_type::i16;
    if (s == "ushort" || s == "uint16") return ply_type::u16;
    if (s == "int" || s == "int32") return ply_type::i32;
    if (s == "uint" || s == "uint32") return ply_type::u32;
    if (s == "float" || s == "float32") return ply_type::f32;
    if (s == "double" || s == "float64") return ply_type::f64;
    return std::nullopt;
}

/// Index of the property named `name` in `e`, or -1.
[[nodiscard]] inline int ply_find(const ply_element& e, std::string_view name) noexcept {
    for (std::size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].name == name) return static_cast<int>(i);
    return -1;
}

/// Reads and checks a PLY header.
[[nodiscard]] inline ply_header read_ply_header(std::string_view bytes, const std::string& file) {
    mesh_text_reader in(bytes, file, '\0');
    ply_header h;
    if (!in.next_line()) throw mesh_read_error({file, 0, 0}, "the file is empty (expected 'ply')");
    const mesh_token magic = in.token();
    if (magic.text != "ply" || !in.line_done())
        in.fail(magic, "expected 'ply' alone on the first line, found " + quoted(magic.text));
    bool format_seen = false;
    const auto type_token = [&](const mesh_token& t) {
        const auto type = ply_type_named(t.text);
        if (!type) in.fail(t, "expected a PLY type (char, uchar, short, ushort, int, uint, float, "
                              "double, or int8 ... float64), found " + quoted(t.text));
        return *type;
    };
    const auto end_of_line = [&](std::string_view after) {
        if (!in.line_done()) {
            const mesh_token extra = in.token();
            in.fail(extra, "expected the end of the line after " + std::string(after) + ", found " +
                               quoted(extra.text));
        }
    };
    while (true) {
        if (!in.next_line())
            throw mesh_read_error(in.here(), "the file ends in its header (no 'end_header' line)");
        const mesh_token key = in.token();
        if (key.text == "comment" || key.text == "obj_info") {
            (void)in.rest_of_line();
        } else if (key.text == "format") {
            const mesh_token f = in.token();
            if (format_seen) in.fail(key, "a second 'format' line");
            if (f.text == "ascii") h.encoding = ply_header::format::ascii;
            else if (f.text == "binary_little_endian") h.encoding = ply_header::format::binary_little;
            else if (f.text == "binary_big_endian") h.encoding = ply_header::format::binary_big;
            else in.fail(f, "expected ascii, binary_little_endian or binary_big_endian, found " +
                                quoted(f.text));
            const mesh_token v = in.token();
            if (v.text != "1.0") in.fail(v, "expected the format version 1.0, found " + quoted(v.text));
            end_of_line("the format");
            format_seen = true;
        } else if (key.text == "element") {
            const mesh_token name = in.token();
            if (name.text.empty()) in.fail(name, "expected the element's name, found the end of the line");
            const mesh_token count = in.token();
            const auto n = parse_count(count.text);
            if (!n) in.fail(count, "expected the element's count, found " + quoted(count.text));
            for (const auto& e : h.elements)
                if (e.name == name.text) in.fail(name, "a second element '" + e.name + "'");
            h.elements.push_back({std::string(name.text), *n, {}, key.line});
            end_of_line("the element's count");
        } else if (key.text == "property") {
            if (h.elements.empty()) in.fail(key, "a property before any element");
            ply_property p;
            mesh_token t = in.token();
            if (t.text == "list") {
                p.list = true;
                p.count = type_token(in.token());
                if (!ply_integer(p.count)) in.fail(t, "a list's count must have an integer type");
                t = in.token();
            }
            p.type = type_token(t);
            const mesh_token name = in.token();
            if (name.text.empty()) in.fail(name, "expected the property's name, found the end of the line");
            p.name = std::string(name.text);
            if (ply_find(h.elements.back(), p.name) >= 0)
                in.fail(name, "a second property '" + p.name + "' in element '" +
                                  h.elements.back().name + "'");
            h.elements.back().properties.push_back(p);
            end_of_line("the property's name");
        } else if (key.text == "end_header") {
            end_of_line("'end_header'");
            break;
        } else {
            in.fail(key, "expected format, comment, obj_info, element, property or end_header, "
                         "found " + quoted(key.text));
        }
    }
    if (!format_seen) throw mesh_read_error(in.here(), "the header has no 'format' line");
    // The data: after the end_header line's '\n' (binary data may contain anything).
    const std::size_t newline = bytes.find('\n', bytes.size() - in.remaining());
    h.data_offset = newline == std::string_view::npos ? bytes.size() : newline + 1;
    h.data_line = in.line() + 1;

    const bool binary = h.encoding != ply_header::format::ascii;
    const std::uint64_t room = bytes.size() - h.data_offset;
    std::uint64_t need = 0; // at least this many bytes of data, summed over the elements
    for (const auto& e : h.elements) {
        const text_position at{file, e.line, 1};
        if (e.properties.empty()) throw mesh_read_error(at, "element '" + e.name + "' has no properties");
        std::uint64_t least = 0;
        for (const auto& p : e.properties) least += binary ? ply_size(p.list ? p.count : p.type) : 2;
        if (e.count > (room + 1) / least || need + e.count * least > room + 1)
            throw mesh_read_error(at, "the header announces " +
                                          count_of(e.count, e.name + " element", e.name + " elements") +
                                          ", more than the " +
                                          std::to_string(room) + " bytes after it can hold");
        need += e.count * least;
        if (e.name == "vertex") {
            for (const char* c : {"x", "y", "z"}) {
                const int i = ply_find(e, c);
                if (i < 0 || e.properties[std::size_t(i)].list)
                    throw mesh_read_error(at, "element 'vertex' has no scalar property '" +
                                                  std::string(c) + "'");
            }
            if (e.count > UINT32_MAX) throw mesh_read_error(at, "more than 2^32 - 1 vertices");
        } else if (e.name == "face") {
            int i = ply_find(e, "vertex_indices");
            if (i < 0) i = ply_find(e, "vertex_index");
            if (i < 0 || !e.properties[std::size_t(i)].list ||
                !ply_integer(e.properties[std::size_t(i)].type))
                throw mesh_read_error(at, "element 'face' has no list of integers 'vertex_indices'");
        }
    }
    return h;
}

} // namespace photon::detail
