#pragma once
/// \file
/// What a block grammar reads with: `block_reader`, a cursor over a scene text's tokens that reads
/// the values after an attribute word (numbers, positive numbers, triples, directions, words) and
/// throws `parse_error` at the offending token with a message that says what was expected; and
/// `block_grammar<Value>`, the grammar of one block kind, specialised beside each kind
/// (scene/camera_grammar.hpp, material_grammar.hpp, sphere_grammar.hpp, plane_grammar.hpp,
/// photon/mesh/grammar.hpp). A reader's kinds are listed once, in its `scene_grammar`
/// (scene/description.hpp).
///
/// Conventions: positions are those of photon/detail/scene_lexer.hpp (1-based, bytes); a value
/// that is missing is reported at the end of the text; messages read
/// `expected <what> after '<attribute>', got '<token>'`.
#include <photon/core/parse_error.hpp>
#include <photon/detail/scene_lexer.hpp>
#include <photon/math/vec.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

namespace photon {

using detail::scene_token;

/// A number of a scene file and the token it was read from.
struct number_token {
    double value = 0.0;
    const scene_token* token = nullptr; ///< nullptr: not given in the file
};

/// The block being read: its kind word, its name, where the kind word is.
struct block {
    std::string_view kind;
    std::string name;
    text_position where;
};

/// A cursor over the tokens of one scene text, with the value readers every grammar shares.
class block_reader {
public:
    /// `file` labels positions; relative file names in the text resolve against `base_dir`.
    block_reader(std::string_view text, std::string file, std::filesystem::path base_dir)
        : lexed_(detail::tokenize_scene(text)), file_(std::move(file)),
          base_dir_(std::move(base_dir)) {}

    // ---- tokens ----------------------------------------------------------------------------------
    /// The token `ahead` places after the next one (0: the next), nullptr past the end.
    [[nodiscard]] const scene_token* peek(std::size_t ahead = 0) const {
        const std::size_t i = next_ + ahead;
        return i < lexed_.tokens.size() ? &lexed_.tokens[i] : nullptr;
    }
    /// The next token (nullptr at the end), and moves past it.
    const scene_token* take() {
        const scene_token* t = peek();
        if (t) ++next_;
        return t;
    }
    /// The index of the next token: what `spelled` and `token` take.
    [[nodiscard]] std::size_t position() const noexcept { return next_; }
    /// The token at index i (< position()).
    [[nodiscard]] const scene_token& token(std::size_t i) const { return lexed_.tokens[i]; }
    /// The label of the text in positions.
    [[nodiscard]] const std::string& file() const noexcept { return file_; }
    /// The folder relative file names resolve against.
    [[nodiscard]] const std::filesystem::path& base_dir() const noexcept { return base_dir_; }

    // ---- positions and messages ------------------------------------------------------------------
    /// The position just past the last character.
    [[nodiscard]] text_position end_position() const {
        return {file_, lexed_.end_line, lexed_.end_column};
    }
    /// The token's position; the end of the text for a missing token.
    [[nodiscard]] text_position at(const scene_token* t) const {
        return t ? text_position{file_, t->line, t->column} : end_position();
    }
    /// `'s'`.
    [[nodiscard]] static std::string quote(std::string_view s) {
        // Appended piece by piece: `"'" + std::string(s)` trips GCC 12's -Wrestrict false positive.
        std::string q;
        q.reserve(s.size() + 2);
        q += '\'';
        q += s;
        q += '\'';
        return q;
    }
    /// The token quoted, or `end of file`.
    [[nodiscard]] static std::string got(const scene_token* t) {
        return t ? quote(t->text) : std::string("end of file");
    }
    /// `kind 'name'`.
    [[nodiscard]] static std::string describe(const block& b) {
        return std::string(b.kind) + " " + quote(b.name);
    }
    /// The tokens [from, position()) as written, separated by spaces.
    [[nodiscard]] std::string spelled(std::size_t from) const {
        std::string s;
        for (std::size_t i = from; i < next_; ++i) {
            if (!s.empty()) s += ' ';
            s += lexed_.tokens[i].text;
        }
        return s;
    }
    /// Throws the parse_error at `where`.
    [[noreturn]] static void fail(text_position where, const std::string& message) {
        throw parse_error(std::move(where), message);
    }
    /// `{` or `}`.
    [[nodiscard]] static bool is_brace(const scene_token* t) {
        return t && (t->text == "{" || t->text == "}");
    }

    // ---- values ----------------------------------------------------------------------------------
    /// One of the `count` finite numbers after `attr`.
    number_token number(const scene_token& attr, int count = 1) {
        const scene_token* t = take();
        const std::string after = " after " + quote(attr.text) + ", got " + got(t);
        const detail::number_result r = t ? detail::parse_number(t->text) : detail::number_result{};
        if (r.status == detail::number_status::not_a_number)
            fail(at(t), "expected " + (count == 1 ? std::string("a number")
                                                  : std::to_string(count) + " numbers") + after);
        if (r.status == detail::number_status::out_of_range)
            fail(at(t), "expected a number within the range of double" + after);
        if (!std::isfinite(r.value)) fail(at(t), "expected a finite number" + after);
        return {r.value, t};
    }
    /// One of the `count` numbers after `attr`, which must be > 0 (radius, worlddim, scale).
    double positive(const scene_token& attr, int count = 1) {
        const number_token n = number(attr, count);
        if (!(n.value > 0.0))
            fail(at(n.token),
                 "expected a number > 0 after " + quote(attr.text) + ", got " + got(n.token));
        return n.value;
    }
    /// Three numbers after `attr`; `count` is how many the attribute takes in all (for messages).
    dvec3 triple(const scene_token& attr, int count = 3) {
        dvec3 v;
        for (int i = 0; i < 3; ++i) v[i] = number(attr, count).value;
        return v;
    }
    /// Three numbers that are normalised later (`what`: "normal", "rotation axis"): zero is
    /// rejected, and so is a vector whose squared length under- or overflows double (normalising
    /// it would give NaN or zero). Errors are at `attr`.
    dvec3 direction(const scene_token& attr, std::string_view what, int count = 3) {
        const std::size_t from = next_;
        const dvec3 v = triple(attr, count);
        const std::string tail = " after " + quote(attr.text) + ", got " + quote(spelled(from));
        if (v == dvec3(0.0)) fail(at(&attr), "expected a non-zero " + std::string(what) + tail);
        const double squared = glm::dot(v, v);
        if (!(squared > 0.0) || !std::isfinite(squared))
            fail(at(&attr),
                 "expected a " + std::string(what) + " whose squared length fits a double" + tail);
        return v;
    }
    /// A word value (material name, file path): anything but a brace or the end of the text.
    const scene_token& word(const scene_token& attr, std::string_view what) {
        const scene_token* t = take();
        if (!t || is_brace(t))
            fail(at(t), "expected " + std::string(what) + " after " + quote(attr.text) +
                            ", got " + got(t));
        return *t;
    }

private:
    detail::scene_tokens lexed_;
    std::size_t next_ = 0;
    std::string file_;
    std::filesystem::path base_dir_;
};

/// The grammar of the blocks whose value is `Value` (a `camera`, a `sphere_description`, ...).
/// Each specialisation has `kind` (the block's word), `attributes` (its attribute words for
/// messages, `material` of objects aside), a `value` filled while reading, `read(in, attr)` (reads
/// the values after `attr` into `value`; false when the kind has no such attribute) and, if the
/// block has checks that need all of it, `finish(in, b)` (run once its `}` is read).
template <class Value>
struct block_grammar;

/// A block kind the parser can read: `block_grammar<Value>` has what its comment lists.
template <class Value>
concept readable_block = requires(block_grammar<Value> g, block_reader& in,
                                  const scene_token& attr) {
    { block_grammar<Value>::kind } -> std::convertible_to<std::string_view>;
    { block_grammar<Value>::attributes } -> std::convertible_to<std::string_view>;
    { g.value } -> std::convertible_to<Value>;
    { g.read(in, attr) } -> std::same_as<bool>;
};

/// `block_grammar<Value>` has a `finish(in, b)`.
template <class Value>
concept finished_block = requires(block_grammar<Value> g, block_reader& in, const block& b) {
    g.finish(in, b);
};

} // namespace photon
