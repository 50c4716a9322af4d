#pragma once
/// \file
/// Photon files: one photon a line, `x y z`, nothing else (spec-notes, "Output and pictures").
/// Writing formats each coordinate with `std::to_chars` (shortest round-trip form) straight into
/// one buffer (`positions_text`, optionally on several threads: the bytes do not depend on it) and
/// writes it at once; reading parses with `std::from_chars` and reports a malformed line as
/// `FILE:LINE:COLUMN: message`. docs/performance.md compares both with raw to_chars/from_chars loops.
#include <photon/core/parallel.hpp>
#include <photon/core/parse_error.hpp>
#include <photon/detail/number_format.hpp>
#include <photon/math/vec.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace photon {

/// Longest `x y z\n` line: three shortest round-trip doubles (at most 24 characters each) and 3 separators.
inline constexpr std::size_t max_position_line = 3 * 24 + 3;

/// Formats the `x y z\n` lines of photons [begin, end) (objects with `position()`) at `out`, which
/// has room for `(end - begin) * max_position_line` bytes; returns the end of what it wrote.
template <class Photons>
char* format_position_lines(const Photons& photons, std::size_t begin, std::size_t end, char* out) {
    for (std::size_t i = begin; i < end; ++i) {
        const auto& x = photons[i].position();
        // Each to_chars has room: a line never exceeds max_position_line.
        out = std::to_chars(out, out + 24, x.x).ptr;
        *out++ = ' ';
        out = std::to_chars(out, out + 24, x.y).ptr;
        *out++ = ' ';
        out = std::to_chars(out, out + 24, x.z).ptr;
        *out++ = '\n';
    }
    return out;
}

/// The text of photon files: `x y z\n` lines appended into one buffer, ready to write.
class positions_text {
public:
    /// Longest line (`max_position_line`).
    static constexpr std::size_t max_line = max_position_line;

    /// Appends a line for every photon of `photons` (anything with `size()` and `operator[]`
    /// giving objects with `position()`), formatted on `threads` threads (0: all).
    template <class Photons>
    void append(const Photons& photons, unsigned threads = 1) {
        const std::size_t n = photons.size();
        constexpr std::size_t piece = 16384; // photons a thread formats at a time
        reserve(size_ + n * max_line);
        if (threads == 1 || n <= piece) {
            size_ = static_cast<std::size_t>(format(photons, 0, n, bytes_.get() + size_) - bytes_.get());
            return;
        }
        // Each piece into its own buffer, then all of them end to end, in order.
        const std::size_t pieces = (n + piece - 1) / piece;
        std::vector<std::unique_ptr<char[]>> parts(pieces);
        std::vector<std::size_t> sizes(pieces);
        parallel_for(n, threads, piece, [&](std::size_t begin, std::size_t end) {
            const std::size_t k = begin / piece;
            parts[k] = std::make_unique_for_overwrite<char[]>((end - begin) * max_line);
            sizes[k] = static_cast<std::size_t>(format(photons, begin, end, parts[k].get()) - parts[k].get());
        });
        for (std::size_t k = 0; k < pieces; ++k) {
            std::memcpy(bytes_.get() + size_, parts[k].get(), sizes[k]);
            size_ += sizes[k];
        }
    }

    /// All the text so far.
    [[nodiscard]] std::string_view view() const noexcept { return {bytes_.get(), size_}; }
    /// The text from byte `from` on.
    [[nodiscard]] std::string_view view(std::size_t from) const noexcept { return view().substr(from); }
    [[nodiscard]] std::size_t size() const noexcept { return size_; }
    void clear() noexcept { size_ = 0; }

private:
    template <class Photons>
    static char* format(const Photons& photons, std::size_t begin, std::size_t end, char* out) {
        return format_position_lines(photons, begin, end, out);
    }

    void reserve(std::size_t capacity) {
        if (capacity <= capacity_) return;
        capacity = std::max(capacity, 2 * capacity_);
        auto bigger = std::make_unique_for_overwrite<char[]>(capacity);
        if (size_ > 0) std::memcpy(bigger.get(), bytes_.get(), size_);
        bytes_ = std::move(bigger);
        capacity_ = capacity;
    }

    std::unique_ptr<char[]> bytes_;
    std::size_t size_ = 0;
    std::size_t capacity_ = 0;
};

/// Writes `x y z` lines to a stream.
template <class Photons>
void write_positions(std::ostream& out, const Photons& photons) {
    positions_text text;
    text.append(photons);
    out.write(text.view().data(), static_cast<std::streamsize>(text.size()));
}

/// Parses `x y z` lines; `file` labels errors. Blank lines are not allowed (a photon file has
/// exactly one photon a line); a trailing newline is. Numbers are separated by spaces or tabs; a
/// line may end in "\r\n".
[[nodiscard]] inline std::vector<dvec3> parse_positions(std::string_view text, const std::string& file) {
    std::vector<dvec3> out;
    out.reserve(text.size() / 48); // a typical line is 45 to 60 characters
    static constexpr const char* names[] = {"x", "y", "z"};
    const auto blank = [](char c) { return c == ' ' || c == '\t'; };
    int line = 1;
    std::size_t pos = 0;
    while (pos < text.size()) {
        const char* const data = text.data() + pos;
        const std::size_t rest = text.size() - pos;
        const void* newline = std::memchr(data, '\n', rest);
        std::size_t length = newline ? static_cast<std::size_t>(static_cast<const char*>(newline) - data) : rest;
        const std::size_t next = pos + length + 1;
        if (length > 0 && data[length - 1] == '\r') --length;
        const std::string_view row(data, length);
        dvec3 v{0.0};
        std::size_t i = 0;
        for (int k = 0; k < 3; ++k) {
            while (i < row.size() && blank(row[i])) ++i;
            const std::size_t start = i;
            while (i < row.size() && !blank(row[i])) ++i;
            const std::string_view token = row.substr(start, i - start);
            if (!detail::parse_number(token, v[k]) || !std::isfinite(v[k])) [[unlikely]] {
                // The slow path: say what is wrong, where.
                const text_position where{file, line, static_cast<int>(start) + 1};
                if (token.empty())
                    throw parse_error(where, std::string("expected 3 numbers 'x y z', got ") +
                                                 std::to_string(k) + (row.empty() ? " (empty line)" : ""));
                if (!std::isfinite(v[k]) && detail::parse_number(token, v[k]))
                    throw parse_error(where, std::string("expected a finite number for ") + names[k] +
                                                 ", got '" + std::string(token) + "'");
                throw parse_error(where, std::string("expected a number for ") + names[k] + ", got '" +
                                             std::string(token) + "'");
            }
        }
        while (i < row.size() && blank(row[i])) ++i;
        if (i < row.size()) [[unlikely]]
            throw parse_error({file, line, static_cast<int>(i) + 1},
                              "expected the end of the line after 'x y z', got '" +
                                  std::string(row.substr(i)) + "'");
        out.push_back(v);
        pos = next;
        ++line;
    }
    return out;
}

/// Reads a photon file. Throws `parse_error` on a malformed line or an unreadable file.
[[nodiscard]] inline std::vector<dvec3> read_positions(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw parse_error({path.string(), 0, 0}, "cannot open photon file");
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    std::string text;
    if (size >= 0) {
        text.resize(static_cast<std::size_t>(size));
        in.seekg(0);
        in.read(text.data(), static_cast<std::streamsize>(size));
        text.resize(static_cast<std::size_t>(in.gcount()));
    } else { // not seekable (a pipe, /dev/stdin): read it as it comes
        in.clear();
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    if (in.bad()) throw parse_error({path.string(), 0, 0}, "cannot read photon file");
    return parse_positions(text, path.string());
}

} // namespace photon
