#pragma once
/// \file
/// The scene-file tokenizer and number reader behind `photon/scene/parser.hpp`. Not for users.
///
/// Conventions:
/// - Tokens are separated by whitespace (space, tab, CR, LF, VT, FF). `{` and `}` are tokens of
///   their own even when written against a word (`ball{` is `ball` then `{`).
/// - `#` starts a comment that runs to the end of the line, wherever it appears (it also ends the
///   word it touches: `2#big` is `2`).
/// - Lines and columns are 1-based; a column counts bytes (a tab is one column), as GCC's
///   default diagnostics do. The end of the text is the position just past its last character.
#include <charconv>
#include <string_view>
#include <system_error>
#include <vector>

namespace photon::detail {

/// One word of a scene file and where its first character is.
struct scene_token {
    std::string_view text;
    int line = 1;
    int column = 1;
};

/// Every token of a text, and the position just past its last character.
struct scene_tokens {
    std::vector<scene_token> tokens;
    int end_line = 1;
    int end_column = 1;
};

/// Splits a scene text into tokens (the views point into `text`).
[[nodiscard]] inline scene_tokens tokenize_scene(std::string_view text) {
    scene_tokens out;
    int line = 1;
    int column = 1;
    std::size_t i = 0;
    const auto is_space = [](char c) {
        return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
    };
    // Advances past text[i], keeping line and column in step.
    const auto step = [&] {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
        ++i;
    };
    while (i < text.size()) {
        const char c = text[i];
        if (is_space(c)) {
            step();
        } else if (c == '#') {
            while (i < text.size() && text[i] != '\n') step();
        } else if (c == '{' || c == '}') {
            out.tokens.push_back({text.substr(i, 1), line, column});
            step();
        } else {
            const std::size_t start = i;
            const scene_token first{{}, line, column};
            while (i < text.size() && !is_space(text[i]) && text[i] != '#' && text[i] != '{' &&
                   text[i] != '}')
                step();
            out.tokens.push_back({text.substr(start, i - start), first.line, first.column});
        }
    }
    out.end_line = line;
    out.end_column = column;
    return out;
}

/// How a token reads as a number.
enum class number_status {
    ok,           ///< a number (possibly NaN or infinite: `nan`, `inf` are numbers here)
    not_a_number, ///< not a number, or not all of the token is one
    out_of_range, ///< a number that double cannot hold (`1e999`, `1e-400`)
};

/// A token read as a number.
struct number_result {
    number_status status = number_status::not_a_number;
    double value = 0.0;
};

/// Reads the whole token as a decimal number: `.7`, `-0.2`, `1e-3`, `+2`. `std::from_chars` does
/// not accept a leading '+', so one is removed here (but not two, nor `+-`).
[[nodiscard]] inline number_result parse_number(std::string_view token) noexcept {
    std::string_view body = token;
    if (!body.empty() && body.front() == '+') {
        body.remove_prefix(1);
        if (!body.empty() && (body.front() == '+' || body.front() == '-')) return {};
    }
    if (body.empty()) return {};
    double value = 0.0;
    const char* const end = body.data() + body.size();
    const auto [ptr, ec] = std::from_chars(body.data(), end, value);
    if (ec == std::errc::invalid_argument || ptr != end) return {};
    if (ec == std::errc::result_out_of_range) return {number_status::out_of_range, 0.0};
    return {number_status::ok, value};
}

} // namespace photon::detail
