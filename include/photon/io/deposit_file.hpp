#pragma once
/// \file
/// Deposit files: a photon map as text, one `deposit` (core/deposit.hpp) a line, after one header
/// line that names the columns:
/// `# x y z dx dy dz nx ny nz r g b surface bounces specular`
/// position (double), arrival direction (into the surface), geometric normal, power in watts (the
/// last nine in float), the surface index, the scattering events before it, and 1 when every one
/// of them was specular (0 otherwise). Numbers are written in the shortest form that reads back to
/// the same bits (`std::to_chars`), so `parse_deposits(deposit_text(v))` is `v`. Lines starting with
/// '#' are comments; a malformed line is a `parse_error` naming FILE:LINE:COLUMN.
#include <photon/core/deposit.hpp>
#include <photon/core/parse_error.hpp>
#include <photon/detail/number_format.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

namespace photon {

/// The header line of a deposit file (without its newline).
inline constexpr std::string_view deposit_file_header = "# x y z dx dy dz nx ny nz r g b surface bounces specular";

/// The text of a deposit file: the header line, then one line a deposit.
[[nodiscard]] inline std::string deposit_text(const std::vector<deposit>& deposits) {
    detail::char_buffer out;
    out.reserve(64 + deposits.size() * 140);
    for (char c : deposit_file_header) out.put(c);
    out.put('\n');
    for (const deposit& d : deposits) {
        for (int k = 0; k < 3; ++k) out.number(d.position[k]).put(' ');
        for (const glm::vec3* v : {&d.direction, &d.normal, &d.power})
            for (int k = 0; k < 3; ++k) out.number((*v)[k]).put(' ');
        out.number(d.surface).put(' ').number(d.bounces).put(' ').put(d.specular_path ? '1' : '0').put('\n');
    }
    return std::string(out.data(), out.size());
}

/// Parses a deposit file's text; `file` labels errors.
[[nodiscard]] inline std::vector<deposit> parse_deposits(std::string_view text, const std::string& file) {
    std::vector<deposit> out;
    int line = 0;
    std::size_t pos = 0;
    const auto blank = [](char c) { return c == ' ' || c == '\t'; };
    static constexpr const char* names[] = {"x", "y", "z", "dx", "dy", "dz", "nx", "ny", "nz", "r", "g", "b",
                                            "surface", "bounces", "specular"};
    while (pos < text.size()) {
        ++line;
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view row = text.substr(pos, end - pos);
        pos = end + 1;
        if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
        if (!row.empty() && row.front() == '#') continue;
        deposit d;
        std::size_t i = 0;
        for (int k = 0; k < 15; ++k) {
            while (i < row.size() && blank(row[i])) ++i;
            const std::size_t start = i;
            while (i < row.size() && !blank(row[i])) ++i;
            const std::string_view token = row.substr(start, i - start);
            const text_position where{file, line, static_cast<int>(start) + 1};
            if (token.empty())
                throw parse_error(where, "expected 15 numbers '" + std::string(deposit_file_header.substr(2)) +
                                             "', got " + std::to_string(k));
            bool ok = false;
            if (k < 3) {
                ok = detail::parse_number(token, d.position[k]) && std::isfinite(d.position[k]);
            } else if (k < 12) {
                float v = 0.0f;
                ok = detail::parse_number(token, v) && std::isfinite(v);
                (k < 6 ? d.direction : k < 9 ? d.normal : d.power)[(k - 3) % 3] = v;
            } else if (k == 12) {
                ok = detail::parse_number(token, d.surface);
            } else if (k == 13) {
                ok = detail::parse_number(token, d.bounces);
            } else {
                ok = token == "0" || token == "1";
                d.specular_path = token == "1";
            }
            if (!ok)
                throw parse_error(where, std::string("expected ") +
                                             (k < 12    ? "a finite number"
                                              : k < 14  ? "a non-negative integer"
                                                        : "0 or 1") +
                                             " for " + names[k] + ", got '" + std::string(token) + "'");
        }
        while (i < row.size() && blank(row[i])) ++i;
        if (i < row.size())
            throw parse_error({file, line, static_cast<int>(i) + 1},
                              "expected the end of the line after 15 numbers, got '" + std::string(row.substr(i)) + "'");
        out.push_back(d);
    }
    return out;
}

/// Reads a deposit file. Throws `parse_error` on a malformed line or an unreadable file.
[[nodiscard]] inline std::vector<deposit> read_deposits(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw parse_error({path.string(), 0, 0}, "cannot open deposit file");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parse_deposits(text, path.string());
}

} // namespace photon
