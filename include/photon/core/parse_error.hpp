#pragma once
/// \file
/// `parse_error`: what the scene reader (and every other reader of text in photon) throws. Its
/// `what()` is `FILE:LINE:COLUMN: message`, the format compilers use and editors jump to.
#include <stdexcept>
#include <string>
#include <utility>

namespace photon {

/// A place in a text: file name (or a label such as `<string>`), 1-based line and column.
struct text_position {
    std::string file;
    int line = 0;
    int column = 0;

    friend bool operator==(const text_position&, const text_position&) = default;
};

/// `file:line:column`, or `file` alone when the line is unknown (0).
[[nodiscard]] inline std::string to_string(const text_position& where) {
    if (where.line <= 0) return where.file;
    return where.file + ':' + std::to_string(where.line) + ':' + std::to_string(where.column);
}

/// Bad input, with where it is and what was expected.
class parse_error : public std::runtime_error {
public:
    parse_error(text_position where, const std::string& message)
        : std::runtime_error(to_string(where) + ": " + message),
          where_(std::move(where)), message_(message) {}

    /// The file name (or label) of the text.
    [[nodiscard]] const std::string& file() const noexcept { return where_.file; }
    /// 1-based line, 0 when the error concerns the whole file.
    [[nodiscard]] int line() const noexcept { return where_.line; }
    /// 1-based column, 0 when the error concerns the whole file.
    [[nodiscard]] int column() const noexcept { return where_.column; }
    /// The position as one value.
    [[nodiscard]] const text_position& where() const noexcept { return where_; }
    /// The message without the position.
    [[nodiscard]] const std::string& message() const noexcept { return message_; }

private:
    text_position where_;
    std::string message_;
};

} // namespace photon
