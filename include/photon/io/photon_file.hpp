#pragma once
/// \file
/// Photon files: one photon a line, `x y z`, nothing else (spec-notes, "Output and pictures").
/// Writing formats each coordinate with `std::to_chars` (shortest round-trip form) into one buffer
/// and writes it at once; reading parses with `std::from_chars` and reports a malformed line as
/// `FILE:LINE:COLUMN: message`.
#include <photon/detail/number_format.hpp>
#include <photon/math/vec.hpp>
#include <photon/scene/parse_error.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace photon {

/// Appends `x y z\n` for every photon of `photons` (any range of objects with `position()`).
template <class Photons>
void format_positions(const Photons& photons, detail::char_buffer& out) {
    for (const auto& p : photons) {
        const auto& x = p.position();
        out.number(x.x).put(' ').number(x.y).put(' ').number(x.z).put('\n');
    }
}

/// Writes `x y z` lines to a stream.
template <class Photons>
void write_positions(std::ostream& out, const Photons& photons) {
    detail::char_buffer buffer;
    format_positions(photons, buffer);
    out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

/// Parses `x y z` lines; `file` labels errors. Blank lines are not allowed (a photon file has
/// exactly one photon a line); a trailing newline is.
[[nodiscard]] inline std::vector<dvec3> parse_positions(std::string_view text, const std::string& file) {
    std::vector<dvec3> out;
    int line = 1;
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view row = text.substr(pos, end - pos);
        if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
        dvec3 v{0.0};
        std::size_t i = 0;
        for (int k = 0; k < 3; ++k) {
            while (i < row.size() && (row[i] == ' ' || row[i] == '\t')) ++i;
            const std::size_t start = i;
            while (i < row.size() && row[i] != ' ' && row[i] != '\t') ++i;
            const std::string_view token = row.substr(start, i - start);
            const text_position where{file, line, static_cast<int>(start) + 1};
            static constexpr const char* names[] = {"x", "y", "z"};
            if (token.empty())
                throw parse_error(where, std::string("expected 3 numbers 'x y z', got ") +
                                             std::to_string(k) + (row.empty() ? " (empty line)" : ""));
            if (!detail::parse_number(token, v[k]))
                throw parse_error(where, std::string("expected a number for ") + names[k] + ", got '" +
                                             std::string(token) + "'");
            if (!std::isfinite(v[k]))
                throw parse_error(where, std::string("expected a finite number for ") + names[k] +
                                             ", got '" + std::string(token) + "'");
        }
        while (i < row.size() && (row[i] == ' ' || row[i] == '\t')) ++i;
        if (i < row.size())
            throw parse_error({file, line, static_cast<int>(i) + 1},
                              "expected the end of the line after 'x y z', got '" +
                                  std::string(row.substr(i)) + "'");
        out.push_back(v);
        pos = end + 1;
        ++line;
    }
    return out;
}

/// Reads a photon file. Throws `parse_error` on a malformed line or an unreadable file.
[[nodiscard]] inline std::vector<dvec3> read_positions(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw parse_error({path.string(), 0, 0}, "cannot open photon file");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parse_positions(text, path.string());
}

} // namespace photon
