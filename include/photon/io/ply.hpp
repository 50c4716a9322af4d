#pragma once
/// \file
/// Photons as a binary little-endian PLY point cloud (Greg Turk's PLY format, as MeshLab,
/// CloudCompare, ParaView, OpenMesh and Python's plyfile read it): one `vertex` element a photon,
/// 52 bytes each, no padding, properties in this order:
///   `double x y z`                       where it stuck (the same doubles as the text files);
///   `float power_r power_g power_b`      its RGB power (the spec starts at 100 each);
///   `float dx dy dz`                     its direction of travel when it arrived (pointing into
///                                        the surface, away from where it came from);
///   `uint surface`                       the index of the surface it stuck to (scene order).
/// The header is ASCII lines ended by '\n' alone: `ply`, `format binary_little_endian 1.0`, the
/// comments, `element vertex N`, the properties, `end_header`; the records follow its last '\n'.
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

namespace photon {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big,
              "ply.hpp writes little-endian bytes from a little- or big-endian host only");

/// Bytes a photon takes in a PLY file: 3 doubles, 6 floats, 1 uint.
inline constexpr std::size_t ply_record_size = 3 * 8 + 6 * 4 + 4;

namespace detail {

/// Writes `value`'s bytes at `out` in little-endian order; returns the end.
template <class T>
char* put_little_endian(char* out, T value) noexcept {
    auto bytes = std::bit_cast<std::array<char, sizeof(T)>>(value);
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
    std::memcpy(out, bytes.data(), sizeof(T));
    return out + sizeof(T);
}

} // namespace detail

/// The header of a file of `count` photons, with a `comment` line for each of `comments` (a
/// newline or carriage return in one becomes a space: a comment is one line).
[[nodiscard]] inline std::string ply_header(std::size_t count, std::span<const std::string> comments) {
    std::string out = "ply\nformat binary_little_endian 1.0\n";
    for (const auto& c : comments) {
        std::string line = c;
        std::replace_if(line.begin(), line.end(), [](char ch) { return ch == '\n' || ch == '\r'; }, ' ');
        out += "comment " + line + "\n";
    }
    out += "element vertex " + std::to_string(count) + "\n";
    for (const char* p : {"double x", "double y", "double z", "float power_r", "float power_g", "float power_b",
                          "float dx", "float dy", "float dz", "uint surface"})
        out += std::string("property ") + p + "\n";
    out += "end_header\n";
    return out;
}

/// Writes the records of photons [begin, end) (objects with `position()`, `power()`,
/// `direction()` and `surface()`) at `out`, which has room for `(end - begin) * ply_record_size`
/// bytes; returns the end.
template <class Photons>
char* format_ply_records(const Photons& photons, std::size_t begin, std::size_t end, char* out) noexcept {
    for (std::size_t i = begin; i < end; ++i) {
        const auto& p = photons[i];
        for (int k = 0; k < 3; ++k) out = detail::put_little_endian(out, double(p.position()[k]));
        for (int k = 0; k < 3; ++k) out = detail::put_little_endian(out, float(p.power()[k]));
        for (int k = 0; k < 3; ++k) out = detail::put_little_endian(out, float(p.direction()[k]));
        out = detail::put_little_endian(out, std::uint32_t(p.surface()));
    }
    return out;
}

} // namespace photon
