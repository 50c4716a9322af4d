#pragma once
/// \file
/// `mesh_read_error`: what the mesh-file readers throw. Its `what()` is `FILE:LINE:COLUMN: message`
/// for the text formats (OFF, OBJ, ASCII PLY, ASCII STL), where an editor can jump to, and
/// `FILE: message` for binary files (the message then names the byte offset) and for errors about
/// the whole file (missing, unknown format).
#include <photon/core/parse_error.hpp>

#include <stdexcept>
#include <string>
#include <utility>

namespace photon {

/// A mesh file could not be read; `what()` says which file, where in it, and what is wrong.
class mesh_read_error : public std::runtime_error {
public:
    /// An error about the whole file, or one that cannot be placed (`what()` is `message`).
    explicit mesh_read_error(const std::string& message) : std::runtime_error(message) {}
    /// An error at a place in the file (`line` 0: the file as a whole, `what()` is `FILE: message`).
    mesh_read_error(text_position where, const std::string& message)
        : std::runtime_error(to_string(where) + ": " + message), where_(std::move(where)) {}

    /// The file, line and column (all empty or 0 when the error has no place).
    [[nodiscard]] const text_position& where() const noexcept { return where_; }
    /// The file's name as given (empty when the error has no place).
    [[nodiscard]] const std::string& file() const noexcept { return where_.file; }
    /// 1-based line, 0 in a binary file or for the file as a whole.
    [[nodiscard]] int line() const noexcept { return where_.line; }
    /// 1-based column (in bytes), 0 in a binary file or for the file as a whole.
    [[nodiscard]] int column() const noexcept { return where_.column; }

private:
    text_position where_;
};

} // namespace photon
