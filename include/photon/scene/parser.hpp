#pragma once
/// \file
/// The scene-file reader. A scene file is a sequence of blocks `KIND NAME { ATTRIBUTE VALUES ... }`;
/// tokens are split by whitespace, `{` and `}` also stand alone, `#` comments to the end of the
/// line (photon/detail/scene_lexer.hpp). Which kinds a reader knows is its `scene_grammar`
/// (scene/description.hpp), a template argument: the core reader (`core_scene_grammar`, the
/// default) knows camera, light, material, plane and sphere; `parse_scene<G>` reads the kinds of
/// G, e.g. `mesh_scene_grammar` (photon/mesh/grammar.hpp) adds `mesh`. Each kind's attributes are
/// read by its `block_grammar` (scene/block_reader.hpp), which lives beside the kind:
/// camera_grammar.hpp, material_grammar.hpp (material, light), sphere_grammar.hpp,
/// plane_grammar.hpp, mesh/grammar.hpp. This file reads what every block shares: the kind word,
/// the name and its namespace, the braces, an object's `material NAME`, unknown words.
///
/// Conventions of the result (`G::description`, `scene_description` for the core reader):
/// - cameras, lights, materials and objects keep the order of the file; an object's `material` is
///   an index into `materials`, resolved after the whole file is read (a material may come after
///   its first use);
/// - each block's `where` is the position of its KIND word;
/// - an attribute given twice keeps its last value.
///
/// Every error is a `parse_error` at the offending token (or, for "missing" errors, at the block or
/// at the end of the text), with a message that says what was expected. A kind the reader does
/// not know is an unknown block kind, whatever another reader would make of it. Names live in
/// four namespaces: materials, objects (every object kind together), lights, cameras.
#include <photon/core/parse_error.hpp>
#include <photon/scene/block_reader.hpp>
#include <photon/scene/description.hpp>

#include <cerrno>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace photon {

/// How strict the reader is.
struct parse_options {
    /// Skip unknown words (and the values after them) with a warning instead of failing.
    bool lenient = false;
};

namespace detail {

template <class V, class Variant>
inline constexpr bool is_alternative = false;
template <class V, class... A>
inline constexpr bool is_alternative<V, std::variant<A...>> = (std::is_same_v<V, A> || ...);

/// One pass over the tokens of a scene text, filling a `Grammar::description`.
template <class Grammar>
class scene_parser {
    static_assert(scene_grammar_type<Grammar>,
                  "photon::parse_scene: the grammar must satisfy photon::scene_grammar_type (a "
                  "photon::scene_grammar<...>, e.g. photon::core_scene_grammar::with<your_kind>)");
    using description = typename Grammar::description;
    using kind_table = typename Grammar::kinds;

public:
    scene_parser(std::string_view text, std::string file, parse_options options,
                 std::filesystem::path base_dir)
        : in_(text, std::move(file), std::move(base_dir)), options_(options) {
        out_.file = in_.file();
    }

    /// Reads every block, then resolves material names.
    description run() {
        while (const scene_token* word = in_.take()) top_level(*word);
        resolve_materials();
        return std::move(out_);
    }

private:
    /// An earlier definition in a namespace.
    struct definition {
        std::string_view kind;
        text_position where;
    };
    using names = std::map<std::string, definition, std::less<>>;
    /// An object's `material NAME`, resolved at the end.
    struct material_use {
        std::string name;
        text_position where; ///< of the NAME token
    };

    template <class V>
    static constexpr bool is_object = is_alternative<V, typename Grammar::geometry>;

    /// "camera, light, material, plane or sphere" (the core reader).
    template <class... K>
    static std::string kind_list(std::tuple<K...>*) {
        constexpr std::string_view words[] = {block_grammar<K>::kind...};
        std::string s;
        for (std::size_t i = 0; i < sizeof...(K); ++i) {
            if (i > 0) s += i + 1 == sizeof...(K) ? " or " : ", ";
            s += words[i];
        }
        return s;
    }
    static std::string kinds() { return kind_list(static_cast<kind_table*>(nullptr)); }
    template <class... K>
    static bool is_kind_of(std::string_view w, std::tuple<K...>*) {
        return ((w == block_grammar<K>::kind) || ...);
    }
    static bool is_kind(std::string_view w) {
        return is_kind_of(w, static_cast<kind_table*>(nullptr));
    }

    // ---- tokens and messages -------------------------------------------------------------------
    static std::string quote(std::string_view s) { return block_reader::quote(s); }
    static std::string got(const scene_token* t) { return block_reader::got(t); }
    static std::string describe(const block& b) { return block_reader::describe(b); }
    static bool is_brace(const scene_token* t) { return block_reader::is_brace(t); }
    text_position at(const scene_token* t) const { return in_.at(t); }
    [[noreturn]] static void fail(text_position where, const std::string& message) {
        block_reader::fail(std::move(where), message);
    }
    void warn(const text_position& where, const std::string& message) {
        out_.warnings.push_back(to_string(where) + ": " + message);
    }

    // ---- blocks --------------------------------------------------------------------------------
    void top_level(const scene_token& kind) {
        if (read_if_kind(kind, static_cast<kind_table*>(nullptr))) return;
        if (is_brace(&kind))
            fail(at(&kind), "expected a block kind (" + kinds() + "), got " + got(&kind));
        else if (options_.lenient) skip_unknown_block(kind);
        else fail(at(&kind), "unknown block kind " + quote(kind.text) + " (expected " + kinds() + ")");
    }

    template <class... K>
    bool read_if_kind(const scene_token& kind, std::tuple<K...>*) {
        return ((kind.text == block_grammar<K>::kind && (read_block<K>(kind), true)) || ...);
    }

    /// The namespace of V's names.
    template <class V>
    names& space() {
        if constexpr (is_object<V>) return objects_;
        else if constexpr (std::is_same_v<V, camera>) return cameras_;
        else if constexpr (std::is_same_v<V, light>) return lights_;
        else return materials_;
    }
    void store(camera&& c) { out_.cameras.push_back(std::move(c)); }
    void store(light&& l) { out_.lights.push_back(std::move(l)); }
    void store(material&& m) { out_.materials.push_back(std::move(m)); }

    /// `NAME { ... }` after the kind word of a V block.
    template <class V>
    void read_block(const scene_token& kind) {
        static_assert(readable_block<V>,
                      "photon::parse_scene: each kind of the photon::scene_grammar must satisfy "
                      "photon::readable_block (specialise photon::block_grammar for it)");
        const block b = open(kind, space<V>());
        block_grammar<V> grammar;
        std::optional<material_use> m;
        while (const scene_token* attr = attribute(b)) {
            if constexpr (is_object<V>) {
                if (attr->text == "material") {
                    m = material_name(*attr);
                    continue;
                }
            }
            if (!grammar.read(in_, *attr))
                unknown_attribute(b, *attr,
                                  std::string(is_object<V> ? "material, " : "") +
                                      std::string(block_grammar<V>::attributes) + " or '}'");
        }
        if constexpr (finished_block<V>) grammar.finish(in_, b);
        if constexpr (is_object<V>) {
            add_object(b, m, std::move(grammar.value));
        } else {
            grammar.value.name = b.name;
            store(std::move(grammar.value));
        }
    }

    /// Reads `NAME {` after a kind word and registers the name in its namespace.
    block open(const scene_token& kind, names& space) {
        const scene_token* name = in_.take();
        if (!name || is_brace(name))
            fail(at(name), "expected a name after " + quote(kind.text) + ", got " + got(name));
        block b{kind.text, std::string(name->text), at(&kind)};
        if (const auto it = space.find(b.name); it != space.end())
            fail(at(name), "duplicate name " + quote(b.name) + ": " + std::string(it->second.kind) +
                               " " + quote(b.name) + " is already defined at " +
                               to_string(it->second.where));
        space.emplace(b.name, definition{kind.text, b.where});
        const scene_token* brace = in_.take();
        if (!brace || brace->text != "{")
            fail(at(brace), "expected '{' after " + describe(b) + ", got " + got(brace));
        return b;
    }

    std::string unclosed(std::string_view what, const text_position& where,
                         const scene_token* t) const {
        return "expected '}' to close " + std::string(what) + " (opened at " + to_string(where) +
               "), got " + got(t);
    }

    /// The next attribute word of `b`, or nullptr once its `}` is read.
    const scene_token* attribute(const block& b) {
        const scene_token* t = in_.take();
        if (!t) fail(in_.end_position(), unclosed(describe(b), b.where, t));
        if (t->text == "}") return nullptr;
        if (t->text == "{")
            fail(at(t), "expected an attribute of " + describe(b) + " or '}', got '{'");
        return t;
    }

    /// An attribute `b` does not have. A block kind here means the `}` was forgotten; otherwise it
    /// is an error, or in lenient mode skipped with the numbers after it.
    void unknown_attribute(const block& b, const scene_token& attr, const std::string& expected) {
        if (is_kind(attr.text)) fail(at(&attr), unclosed(describe(b), b.where, &attr));
        if (!options_.lenient)
            fail(at(&attr), "unknown attribute " + quote(attr.text) + " in " + describe(b) +
                                " (expected " + expected + ")");
        while (in_.peek() && parse_number(in_.peek()->text).status != number_status::not_a_number)
            in_.take();
        warn(at(&attr), "skipped unknown attribute " + quote(attr.text) + " in " + describe(b));
    }

    /// Lenient mode: an unknown top-level word; `WORD {...}` and `WORD NAME {...}` go whole.
    void skip_unknown_block(const scene_token& kind) {
        std::string what = "block kind " + quote(kind.text);
        std::string opened = std::string(kind.text);
        if (in_.peek() && in_.peek()->text == "{") {
            in_.take();
        } else if (in_.peek() && !is_brace(in_.peek()) && in_.peek(1) && in_.peek(1)->text == "{") {
            const scene_token* name = in_.take();
            opened += " " + quote(name->text);
            what += " (block " + quote(name->text) + ")";
            in_.take();
        } else {
            warn(at(&kind), "skipped unknown word " + quote(kind.text));
            return;
        }
        for (int depth = 1; depth > 0;) {
            const scene_token* t = in_.take();
            if (!t) fail(in_.end_position(), unclosed(opened, at(&kind), t));
            if (t->text == "{") ++depth;
            else if (t->text == "}") --depth;
        }
        warn(at(&kind), "skipped unknown " + what);
    }

    /// `material NAME` of an object.
    material_use material_name(const scene_token& attr) {
        const scene_token& t = in_.word(attr, "a material name");
        return {std::string(t.text), at(&t)};
    }

    template <class Geometry>
    void add_object(const block& b, const std::optional<material_use>& m, Geometry geometry) {
        if (!m)
            fail(b.where,
                 "expected 'material NAME' in " + describe(b) + " (every object needs a material)");
        uses_.push_back(*m);
        typename Grammar::object d;
        d.name = b.name;
        d.kind = std::string(b.kind);
        d.where = b.where;
        d.geometry = std::move(geometry);
        out_.objects.push_back(std::move(d));
    }

    /// Object i used uses_[i]; every name must be a material of the file.
    void resolve_materials() {
        std::map<std::string, std::size_t, std::less<>> index;
        for (std::size_t i = 0; i < out_.materials.size(); ++i)
            index.emplace(out_.materials[i].name, i);
        for (std::size_t i = 0; i < uses_.size(); ++i) {
            const auto it = index.find(uses_[i].name);
            auto& d = out_.objects[i];
            if (it == index.end())
                fail(uses_[i].where, "unknown material " + quote(uses_[i].name) + " for " +
                                         d.kind + " " + quote(d.name) +
                                         " (no material block has that name)");
            d.material = it->second;
        }
    }

    block_reader in_;
    parse_options options_;
    description out_;
    names materials_, objects_, lights_, cameras_;
    std::vector<material_use> uses_; ///< one per object, in order
};

} // namespace detail

/// Reads a scene from text with the block kinds of `Grammar` (the core reader's by default);
/// `file` labels positions in errors. Relative file names (a mesh's) resolve against `base_dir`.
template <class Grammar = core_scene_grammar>
[[nodiscard]] typename Grammar::description
parse_scene(std::string_view text, std::string file = "<string>", parse_options options = {},
            const std::filesystem::path& base_dir = {}) {
    return detail::scene_parser<Grammar>(text, std::move(file), options, base_dir).run();
}

/// Reads a scene file with the block kinds of `Grammar`; relative file names in it resolve
/// against its folder.
template <class Grammar = core_scene_grammar>
[[nodiscard]] typename Grammar::description read_scene_file(const std::filesystem::path& path,
                                                            parse_options options = {}) {
    const std::string label = path.string();
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw parse_error({label, 0, 0}, "cannot open scene file: it is a directory");
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        const int e = errno;
        throw parse_error({label, 0, 0}, e != 0 ? "cannot open scene file: " +
                                                      std::generic_category().message(e)
                                                : std::string("cannot open scene file"));
    }
    std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw parse_error({label, 0, 0}, "cannot read scene file");
    return parse_scene<Grammar>(text, label, options, path.parent_path());
}

} // namespace photon
