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
#include <photon/detail/number_format.hpp>

#include <string_view>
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

/// A token read as a number (`nan` and `inf` are numbers here; the reader rejects them).
struct number_result {
    number_status status = number_status::not_a_number;
    double value = 0.0;
};

/// Reads the whole token as a decimal number: `.7`, `-0.2`, `1e-3`, `+2` (the '+' rule is
/// `read_whole_number`'s, photon/detail/number_format.hpp).
[[nodiscard]] inline number_result parse_number(std::string_view token) noexcept {
    double value = 0.0;
    const number_status status = read_whole_number(token, value);
    return {status, status == number_status::ok ? value : 0.0};
}

} // namespace photon::detail
