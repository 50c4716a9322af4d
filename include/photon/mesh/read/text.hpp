#pragma once
/// \file
/// The line and token reader shared by the text mesh formats (OFF, OBJ, ASCII PLY, ASCII STL), and
/// the number parsers they read coordinates and counts with.
///
/// Conventions: lines end at '\n' ('\r' before it is a blank, so CRLF files read the same);
/// tokens are separated by spaces, tabs, '\r', '\v' and '\f'; a comment character (OFF and OBJ:
/// '#') ends the line's tokens. Lines and columns count from 1; a column counts bytes.
///
/// Numbers are parsed the way OpenMesh's readers parse them (photon read every mesh file with
/// OpenMesh before, and must read good files to the same bits): `float` coordinates with
/// `std::from_chars<float>` (correctly rounded, as libstdc++'s `istream >> float`, which calls
/// strtof), or, where OpenMesh reads a double and narrows it (OBJ, PLY `double`), with
/// `std::from_chars<double>` and a cast. Unlike `istream >>`, a token is a number only if all of it
/// is; "nan" and "inf" parse, and are refused as non-finite coordinates.
#include <photon/mesh/read/error.hpp>

#include <algorithm>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace photon::detail {

/// A token of a text mesh file and where it starts.
struct mesh_token {
    std::string_view text;
    int line = 0;
    int column = 0;
};

/// Reads a text mesh file line by line, token by token, keeping line and column.
class mesh_text_reader {
public:
    /// `comment` ends a line's tokens where it starts a token ('\0': no comments); `first_line`
    /// is the line `text` starts on (the data after a PLY header).
    mesh_text_reader(std::string_view text, std::string file, char comment,
                     int first_line = 1) noexcept
        : text_(text), file_(std::move(file)), comment_(comment), line_(first_line) {}

    /// Moves to the next line that has a token; false at the end of the file.
    bool next_line() noexcept {
        while (true) {
            if (started_) {
                while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
                if (pos_ == text_.size()) return false;
                ++pos_;
                ++line_;
            }
            started_ = true;
            line_start_ = pos_;
            skip_blanks();
            if (!line_done()) return true;
            if (pos_ == text_.size()) return false;
        }
    }

    /// True when the current line has no token left.
    [[nodiscard]] bool line_done() noexcept {
        skip_blanks();
        return pos_ == text_.size() || text_[pos_] == '\n' ||
               (comment_ != '\0' && text_[pos_] == comment_);
    }

    /// The next token of the current line; an empty token (placed at the line's end) when none.
    mesh_token token() noexcept {
        skip_blanks();
        mesh_token t{{}, line_, column()};
        if (line_done()) return t;
        const std::size_t begin = pos_;
        while (pos_ < text_.size() && !blank(text_[pos_]) && text_[pos_] != '\n' &&
               !(comment_ != '\0' && text_[pos_] == comment_))
            ++pos_;
        t.text = text_.substr(begin, pos_ - begin);
        return t;
    }

    /// The rest of the current line (without its end), for names and comments; the line is done.
    std::string_view rest_of_line() noexcept {
        skip_blanks();
        const std::size_t begin = pos_;
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        std::string_view rest = text_.substr(begin, pos_ - begin);
        while (!rest.empty() && (blank(rest.back()))) rest.remove_suffix(1);
        return rest;
    }

    /// Bytes from the current position to the end of the file.
    [[nodiscard]] std::size_t remaining() const noexcept { return text_.size() - pos_; }
    /// The current line (1-based).
    [[nodiscard]] int line() const noexcept { return line_; }
    /// The file's name, as errors give it.
    [[nodiscard]] const std::string& file() const noexcept { return file_; }
    /// Where a token starts.
    [[nodiscard]] text_position at(const mesh_token& t) const { return {file_, t.line, t.column}; }
    /// Where the reader is (the end of the file once the lines are done).
    [[nodiscard]] text_position here() const { return {file_, line_, column()}; }

    /// Throws a `mesh_read_error` at a token.
    [[noreturn]] void fail(const mesh_token& t, const std::string& message) const {
        throw mesh_read_error(at(t), message);
    }

private:
    static bool blank(char c) noexcept {
        return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
    }
    void skip_blanks() noexcept {
        while (pos_ < text_.size() && blank(text_[pos_])) ++pos_;
    }
    [[nodiscard]] int column() const noexcept {
        return static_cast<int>(std::min<std::size_t>(pos_ - line_start_ + 1, INT32_MAX));
    }

    std::string_view text_;
    std::string file_;
    char comment_;
    std::size_t pos_ = 0;
    std::size_t line_start_ = 0;
    int line_;
    bool started_ = false;
};

/// How a token is shown in a message: quoted, cut at 40 characters; "the end of the line" for none.
[[nodiscard]] inline std::string quoted(std::string_view token) {
    if (token.empty()) return "the end of the line";
    std::string out = "'";
    for (const char c : token.substr(0, 40))
        out += (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) ? '?' : c;
    return out + (token.size() > 40 ? "...'" : "'");
}

/// "1 face", "2 faces": a count and its noun.
[[nodiscard]] inline std::string count_of(std::uint64_t n, std::string_view one,
                                          std::string_view many) {
    return std::to_string(n) + " " + std::string(n == 1 ? one : many);
}

/// A whole token as a double (an optional leading '+', as strtod allows); nullopt if it is not one.
/// Overflow gives +-inf and underflow 0 or a subnormal, as strtod.
[[nodiscard]] inline std::optional<double> parse_double(std::string_view s) noexcept {
    if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (end != s.data() + s.size() || s.empty()) return std::nullopt;
    if (ec == std::errc::result_out_of_range) {
        // from_chars leaves v alone out of range: underflow (to 0) if the exponent is negative,
        // or, without one, if the first non-zero digit comes after the point; overflow otherwise.
        const bool negative = s[0] == '-';
        const auto e = s.find_first_of("eE");
        bool tiny = false;
        if (e != std::string_view::npos) {
            tiny = e + 1 < s.size() && s[e + 1] == '-';
        } else {
            const auto point = s.find('.');
            const auto digit = s.find_first_of("123456789");
            tiny = point != std::string_view::npos && digit != std::string_view::npos && digit > point;
        }
        v = tiny ? (negative ? -0.0 : 0.0)
                 : (negative ? -std::numeric_limits<double>::infinity()
                             : std::numeric_limits<double>::infinity());
    } else if (ec != std::errc()) {
        return std::nullopt;
    }
    return v;
}

/// A whole token as a float, rounded once from the decimal (as strtof); nullopt if not a number.
[[nodiscard]] inline std::optional<float> parse_float(std::string_view s) noexcept {
    std::string_view t = s;
    if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
    float v = 0.0f;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (end != t.data() + t.size() || t.empty()) return std::nullopt;
    if (ec == std::errc()) return v;
    if (ec != std::errc::result_out_of_range) return std::nullopt;
    // Out of float's range: through double, to +-inf or to zero / a subnormal (twice rounded
    // there, a difference of at most one subnormal ulp from strtof).
    const auto d = parse_double(s);
    if (!d) return std::nullopt;
    if (std::abs(*d) > static_cast<double>(FLT_MAX))
        return *d < 0 ? -std::numeric_limits<float>::infinity()
                      : std::numeric_limits<float>::infinity();
    return static_cast<float>(*d);
}

/// A double narrowed to float as OpenMesh's `Vec3f(double...)` does, without the UB of casting a
/// double beyond float's range: those become +-inf (and are then refused as non-finite).
[[nodiscard]] inline float narrow_to_float(double d) noexcept {
    if (std::isnan(d)) return std::numeric_limits<float>::quiet_NaN();
    if (std::abs(d) > static_cast<double>(FLT_MAX))
        return d < 0 ? -std::numeric_limits<float>::infinity()
                     : std::numeric_limits<float>::infinity();
    return static_cast<float>(d);
}

/// A whole token as a non-negative integer below 2^63; nullopt if it is not one.
[[nodiscard]] inline std::optional<std::uint64_t> parse_count(std::string_view s) noexcept {
    if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty() ||
        v > (std::uint64_t(1) << 62))
        return std::nullopt;
    return v;
}

/// A whole token as a signed integer; nullopt if it is not one (or beyond +-2^62).
[[nodiscard]] inline std::optional<std::int64_t> parse_integer(std::string_view s) noexcept {
    if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    constexpr std::int64_t limit = std::int64_t(1) << 62;
    if (ec != std::errc() || end != s.data() + s.size() || s.empty() || v > limit || v < -limit)
        return std::nullopt;
    return v;
}

/// How a coordinate token is rounded: once to float (OFF, STL, PLY `float`), or to double and
/// then to float (OBJ, PLY `double`), as OpenMesh's readers do.
enum class coordinate_rounding { to_float, through_double };

/// Reads a coordinate token; throws at it if it is not a number or not a finite float.
[[nodiscard]] inline double read_coordinate(const mesh_text_reader& in, const mesh_token& t,
                                            coordinate_rounding rounding) {
    if (t.text.empty()) in.fail(t, "expected a coordinate, found the end of the line");
    const std::optional<float> v = rounding == coordinate_rounding::to_float
                                       ? parse_float(t.text)
                                       : [&]() -> std::optional<float> {
                                             const auto d = parse_double(t.text);
                                             if (!d) return std::nullopt;
                                             return narrow_to_float(*d);
                                         }();
    if (!v) in.fail(t, "expected a coordinate, found " + quoted(t.text) + " (not a number)");
    if (!std::isfinite(*v)) {
        const auto d = parse_double(t.text);
        if (d && std::isfinite(*d))
            in.fail(t, "the coordinate " + quoted(t.text) + " is beyond a float's range (+-3.4e38)");
        in.fail(t, "the coordinate " + quoted(t.text) + " is not finite");
    }
    return static_cast<double>(*v);
}

/// Reads a vertex index token of a file with `vertices` vertices, counted from `base`.
[[nodiscard]] inline std::uint32_t read_vertex_index(const mesh_text_reader& in,
                                                     const mesh_token& t, std::uint64_t vertices,
                                                     std::int64_t base) {
    if (t.text.empty()) in.fail(t, "expected a vertex index, found the end of the line");
    const auto v = parse_integer(t.text);
    if (!v) in.fail(t, "expected a vertex index, found " + quoted(t.text) + " (not an integer)");
    if (*v < base || static_cast<std::uint64_t>(*v - base) >= vertices)
        in.fail(t, "vertex index " + std::string(t.text) + " is out of range: the file has " +
                       std::to_string(vertices) + " vertices" +
                       (vertices == 0 ? std::string()
                                      : " (" + std::to_string(base) + " to " +
                                            std::to_string(static_cast<std::int64_t>(vertices) -
                                                           1 + base) +
                                            ")"));
    return static_cast<std::uint32_t>(*v - base);
}

/// Refuses what is left on the line unless every token is a number (colours, normals...).
inline void skip_numbers(mesh_text_reader& in, std::string_view what) {
    while (!in.line_done()) {
        const mesh_token t = in.token();
        if (!parse_double(t.text))
            in.fail(t, "expected a number (" + std::string(what) + ") or the end of the line, found " +
                           quoted(t.text));
    }
}

} // namespace photon::detail
