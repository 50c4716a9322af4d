#pragma once
/// \file
/// The scene-file reader. A scene file is a sequence of blocks `KIND NAME { ATTRIBUTE VALUES ... }`
/// (kinds: camera, light, material, plane, sphere, mesh); tokens are split by whitespace, `{` and
/// `}` also stand alone, `#` comments to the end of the line (photon/detail/scene_lexer.hpp).
///
/// Conventions of the result (`scene_description`):
/// - cameras, lights, materials and objects keep the order of the file; an object's `material` is
///   an index into `materials`, resolved after the whole file is read (a material may come after
///   its first use);
/// - each block's `where` is the position of its KIND word;
/// - an attribute given twice keeps its last value.
///
/// Every error is a `parse_error` at the offending token (or, for "missing" errors, at the block or
/// at the end of the text), with a message that says what was expected. Names live in four
/// namespaces: materials, objects (sphere, plane and mesh together), lights, cameras.
#include <photon/core/parse_error.hpp>
#include <photon/detail/scene_lexer.hpp>
#include <photon/scene/description.hpp>

#include <cerrno>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace photon {

/// How strict the reader is.
struct parse_options {
    /// Skip unknown words (and the values after them) with a warning instead of failing.
    bool lenient = false;
};

/// Reads a scene from text; `file` labels positions in errors. Relative mesh paths are resolved
/// against `base_dir`.
inline scene_description parse_scene(std::string_view text, std::string file = "<string>",
                                     parse_options options = {},
                                     const std::filesystem::path& base_dir = {});

/// Reads a scene file; mesh paths resolve against its folder.
inline scene_description read_scene_file(const std::filesystem::path& path,
                                         parse_options options = {});

namespace detail {

/// One pass over the tokens of a scene text, filling a `scene_description`.
class scene_parser {
public:
    scene_parser(std::string_view text, std::string file, parse_options options,
                 std::filesystem::path base_dir)
        : lexed_(tokenize_scene(text)), options_(options), base_dir_(std::move(base_dir)) {
        out_.file = std::move(file);
    }

    /// Reads every block, then resolves material names.
    scene_description run() {
        while (const scene_token* word = take()) top_level(*word);
        resolve_materials();
        return std::move(out_);
    }

private:
    /// The block being read: its kind word, its name, where the kind word is.
    struct block {
        std::string_view kind;
        std::string name;
        text_position where;
    };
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

    static constexpr std::string_view kinds_ = "camera, light, material, plane, sphere or mesh";

    static bool is_kind(std::string_view w) {
        return w == "camera" || w == "light" || w == "material" || w == "plane" ||
               w == "sphere" || w == "mesh";
    }
    static bool is_brace(const scene_token* t) { return t && (t->text == "{" || t->text == "}"); }

    // ---- tokens and messages -------------------------------------------------------------------
    const scene_token* peek(std::size_t ahead = 0) const {
        const std::size_t i = next_ + ahead;
        return i < lexed_.tokens.size() ? &lexed_.tokens[i] : nullptr;
    }
    const scene_token* take() {
        const scene_token* t = peek();
        if (t) ++next_;
        return t;
    }
    text_position end_position() const {
        return {out_.file, lexed_.end_line, lexed_.end_column};
    }
    /// The token's position; the end of the text for a missing token.
    text_position at(const scene_token* t) const {
        return t ? text_position{out_.file, t->line, t->column} : end_position();
    }
    static std::string quote(std::string_view s) {
        // Appended piece by piece: `"'" + std::string(s)` trips GCC 12's -Wrestrict false positive.
        std::string q;
        q.reserve(s.size() + 2);
        q += '\'';
        q += s;
        q += '\'';
        return q;
    }
    static std::string got(const scene_token* t) {
        return t ? quote(t->text) : std::string("end of file");
    }
    static std::string describe(const block& b) {
        return std::string(b.kind) + " " + quote(b.name);
    }
    /// The tokens [from, next_) as written, separated by spaces.
    std::string spelled(std::size_t from) const {
        std::string s;
        for (std::size_t i = from; i < next_; ++i) {
            if (!s.empty()) s += ' ';
            s += lexed_.tokens[i].text;
        }
        return s;
    }
    [[noreturn]] static void fail(text_position where, const std::string& message) {
        throw parse_error(std::move(where), message);
    }
    void warn(const text_position& where, const std::string& message) {
        out_.warnings.push_back(to_string(where) + ": " + message);
    }

    // ---- values --------------------------------------------------------------------------------
    /// Takes one of the `count` numbers after `attr`; returns it and its token.
    std::pair<double, const scene_token*> take_number(const scene_token& attr, int count) {
        const scene_token* t = take();
        const std::string after = " after " + quote(attr.text) + ", got " + got(t);
        const number_result r = t ? parse_number(t->text) : number_result{};
        if (r.status == number_status::not_a_number)
            fail(at(t), "expected " + (count == 1 ? std::string("a number")
                                                  : std::to_string(count) + " numbers") + after);
        if (r.status == number_status::out_of_range)
            fail(at(t), "expected a number within the range of double" + after);
        if (!std::isfinite(r.value)) fail(at(t), "expected a finite number" + after);
        return {r.value, t};
    }
    /// One of `count` numbers that must be > 0 (radius, worlddim, scale).
    double positive(const scene_token& attr, int count) {
        const auto [value, t] = take_number(attr, count);
        if (!(value > 0.0))
            fail(at(t), "expected a number > 0 after " + quote(attr.text) + ", got " + got(t));
        return value;
    }
    dvec3 triple(const scene_token& attr, int count = 3) {
        dvec3 v;
        for (int i = 0; i < 3; ++i) v[i] = take_number(attr, count).first;
        return v;
    }
    /// A direction is normalised later: zero is rejected, and so is a vector whose squared length
    /// under- or overflows double (normalising it would give NaN or zero). `from` is the index of
    /// its first token.
    void check_direction(const scene_token& attr, const dvec3& v, std::string_view what,
                         std::size_t from) const {
        const std::string tail = " after " + quote(attr.text) + ", got " + quote(spelled(from));
        if (v == dvec3(0.0)) fail(at(&attr), "expected a non-zero " + std::string(what) + tail);
        const double squared = glm::dot(v, v);
        if (!(squared > 0.0) || !std::isfinite(squared))
            fail(at(&attr),
                 "expected a " + std::string(what) + " whose squared length fits a double" + tail);
    }
    /// A word value (material name, file path): anything but a brace or the end of the text.
    const scene_token& word(const scene_token& attr, std::string_view what) {
        const scene_token* t = take();
        if (!t || is_brace(t))
            fail(at(t), "expected " + std::string(what) + " after " + quote(attr.text) +
                            ", got " + got(t));
        return *t;
    }

    // ---- blocks --------------------------------------------------------------------------------
    void top_level(const scene_token& kind) {
        const std::string_view k = kind.text;
        if (k == "camera") camera_block(open(kind, cameras_));
        else if (k == "light") light_block(open(kind, lights_));
        else if (k == "material") material_block(open(kind, materials_));
        else if (k == "sphere") sphere_block(open(kind, objects_));
        else if (k == "plane") plane_block(open(kind, objects_));
        else if (k == "mesh") mesh_block(open(kind, objects_));
        else if (is_brace(&kind))
            fail(at(&kind),
                 "expected a block kind (" + std::string(kinds_) + "), got " + got(&kind));
        else if (options_.lenient) skip_unknown_block(kind);
        else
            fail(at(&kind),
                 "unknown block kind " + quote(k) + " (expected " + std::string(kinds_) + ")");
    }

    /// Reads `NAME {` after a kind word and registers the name in its namespace.
    block open(const scene_token& kind, names& space) {
        const scene_token* name = take();
        if (!name || is_brace(name))
            fail(at(name), "expected a name after " + quote(kind.text) + ", got " + got(name));
        block b{kind.text, std::string(name->text), at(&kind)};
        if (const auto it = space.find(b.name); it != space.end())
            fail(at(name), "duplicate name " + quote(b.name) + ": " + std::string(it->second.kind) +
                               " " + quote(b.name) + " is already defined at " +
                               to_string(it->second.where));
        space.emplace(b.name, definition{kind.text, b.where});
        const scene_token* brace = take();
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
        const scene_token* t = take();
        if (!t) fail(end_position(), unclosed(describe(b), b.where, t));
        if (t->text == "}") return nullptr;
        if (t->text == "{")
            fail(at(t), "expected an attribute of " + describe(b) + " or '}', got '{'");
        return t;
    }

    /// An attribute `b` does not have. A block kind here means the `}` was forgotten; otherwise it
    /// is an error, or in lenient mode skipped with the numbers after it.
    void unknown_attribute(const block& b, const scene_token& attr, std::string_view expected) {
        if (is_kind(attr.text)) fail(at(&attr), unclosed(describe(b), b.where, &attr));
        if (!options_.lenient)
            fail(at(&attr), "unknown attribute " + quote(attr.text) + " in " + describe(b) +
                                " (expected " + std::string(expected) + ")");
        while (peek() && parse_number(peek()->text).status != number_status::not_a_number) take();
        warn(at(&attr), "skipped unknown attribute " + quote(attr.text) + " in " + describe(b));
    }

    /// Lenient mode: an unknown top-level word; `WORD {...}` and `WORD NAME {...}` go whole.
    void skip_unknown_block(const scene_token& kind) {
        std::string what = "block kind " + quote(kind.text);
        std::string opened = std::string(kind.text);
        if (peek() && peek()->text == "{") {
            take();
        } else if (peek() && !is_brace(peek()) && peek(1) && peek(1)->text == "{") {
            const scene_token* name = take();
            opened += " " + quote(name->text);
            what += " (block " + quote(name->text) + ")";
            take();
        } else {
            warn(at(&kind), "skipped unknown word " + quote(kind.text));
            return;
        }
        for (int depth = 1; depth > 0;) {
            const scene_token* t = take();
            if (!t) fail(end_position(), unclosed(opened, at(&kind), t));
            if (t->text == "{") ++depth;
            else if (t->text == "}") --depth;
        }
        warn(at(&kind), "skipped unknown " + what);
    }

    void camera_block(const block& b) {
        camera c;
        c.name = b.name;
        while (const scene_token* attr = attribute(b)) {
            const std::string_view a = attr->text;
            if (a == "pixeldim") {
                c.width = pixel_count(*attr);
                c.height = pixel_count(*attr);
            } else if (a == "worlddim") {
                c.world_width = positive(*attr, 2);
                c.world_height = positive(*attr, 2);
            } else if (a == "viewpoint") {
                const std::size_t from = next_;
                c.viewpoint = triple(*attr);
                // The eye looks toward -z through the image plane z = 0 (camera.hpp): an eye on or
                // behind that plane sees nothing of it.
                if (!(c.viewpoint.z > 0.0))
                    fail(at(&lexed_.tokens[from + 2]),
                         "expected a viewpoint in front of the image plane (z > 0) after "
                         "'viewpoint', got " + quote(spelled(from)));
            } else {
                unknown_attribute(b, *attr, "pixeldim, worlddim, viewpoint or '}'");
            }
        }
        out_.cameras.push_back(std::move(c));
    }

    /// One side of `pixeldim`. The spec rejects <= 0; we also reject 1, because pixel (i, j) is
    /// at i/(W-1)·WW, j/(H-1)·WH: a one-pixel side would divide by zero.
    int pixel_count(const scene_token& attr) {
        const scene_token* t = take();
        const number_result r = t ? parse_number(t->text) : number_result{};
        if (r.status != number_status::ok || !(r.value >= 2.0) ||
            r.value > double(std::numeric_limits<int>::max()) || std::floor(r.value) != r.value)
            fail(at(t), "expected 2 integers >= 2 after " + quote(attr.text) + ", got " + got(t));
        return static_cast<int>(r.value);
    }

    void light_block(const block& b) {
        light l;
        l.name = b.name;
        while (const scene_token* attr = attribute(b)) {
            const std::string_view a = attr->text;
            if (a == "location") l.location = triple(*attr);
            else if (a == "emissivity") l.emissivity = triple(*attr);
            else unknown_attribute(b, *attr, "location, emissivity or '}'");
        }
        out_.lights.push_back(std::move(l));
    }

    void material_block(const block& b) {
        material m;
        m.name = b.name;
        const scene_token* ior_token = nullptr;
        const scene_token* alpha_token = nullptr;
        while (const scene_token* attr = attribute(b)) {
            const std::string_view a = attr->text;
            if (a == "ambient") m.ambient = triple(*attr);
            else if (a == "diffuse") m.diffuse = triple(*attr);
            else if (a == "specular") m.specular = triple(*attr);
            else if (a == "alpha") std::tie(m.alpha, alpha_token) = take_number(*attr, 1);
            else if (a == "ior") std::tie(m.ior, ior_token) = take_number(*attr, 1);
            else unknown_attribute(b, *attr, "ambient, diffuse, specular, alpha, ior or '}'");
        }
        // Only a refracting material divides by its ior; the unset ior (1) is always valid, so a
        // bad ior here was written, and the error goes to its token.
        if (m.transmissive() && !(m.ior > 0.0))
            fail(at(ior_token), "expected a number > 0 after 'ior', got " + got(ior_token) +
                                    " (" + describe(b) + " is transmissive: alpha " +
                                    std::string(alpha_token->text) + ")");
        out_.materials.push_back(std::move(m));
    }

    /// `material NAME` of an object.
    material_use material_name(const scene_token& attr) {
        const scene_token& t = word(attr, "a material name");
        return {std::string(t.text), at(&t)};
    }

    template <class Geometry>
    void add_object(const block& b, const std::optional<material_use>& m, Geometry geometry) {
        if (!m)
            fail(b.where,
                 "expected 'material NAME' in " + describe(b) + " (every object needs a material)");
        uses_.push_back(*m);
        object_description d;
        d.name = b.name;
        d.kind = std::string(b.kind);
        d.where = b.where;
        d.geometry = std::move(geometry);
        out_.objects.push_back(std::move(d));
    }

    void sphere_block(const block& b) {
        sphere_description g;
        std::optional<material_use> m;
        while (const scene_token* attr = attribute(b)) {
            const std::string_view a = attr->text;
            if (a == "material") m = material_name(*attr);
            else if (a == "center") g.center = triple(*attr);
            else if (a == "radius") g.radius = positive(*attr, 1);
            else unknown_attribute(b, *attr, "material, center, radius or '}'");
        }
        add_object(b, m, g);
    }

    void plane_block(const block& b) {
        plane_description g;
        std::optional<material_use> m;
        while (const scene_token* attr = attribute(b)) {
            const std::string_view a = attr->text;
            if (a == "material") {
                m = material_name(*attr);
            } else if (a == "normal") {
                const std::size_t from = next_;
                g.normal = triple(*attr);
                check_direction(*attr, g.normal, "normal", from);
            } else if (a == "point") {
                g.point = triple(*attr);
            } else {
                unknown_attribute(b, *attr, "material, normal, point or '}'");
            }
        }
        add_object(b, m, g);
    }

    void mesh_block(const block& b) {
        mesh_description g;
        std::optional<material_use> m;
        bool has_file = false;
        while (const scene_token* attr = attribute(b)) {
            const std::string_view a = attr->text;
            if (a == "material") {
                m = material_name(*attr);
            } else if (a == "file") {
                g.file = std::string(word(*attr, "a file path").text);
                const std::filesystem::path p(g.file);
                g.resolved_file = p.is_absolute() ? g.file : (base_dir_ / p).string();
                has_file = true;
            } else if (a == "scale") {
                g.scale = positive(*attr, 1);
            } else if (a == "translate") {
                g.translate = triple(*attr);
            } else if (a == "rotate") {
                const std::size_t from = next_;
                g.rotate_axis = triple(*attr, 4);
                check_direction(*attr, g.rotate_axis, "rotation axis", from);
                g.rotate_degrees = take_number(*attr, 4).first;
            } else {
                unknown_attribute(b, *attr, "material, file, scale, translate, rotate or '}'");
            }
        }
        if (!has_file) fail(b.where, "expected 'file PATH' in " + describe(b));
        add_object(b, m, std::move(g));
    }

    /// Object i used uses_[i]; every name must be a material of the file.
    void resolve_materials() {
        std::map<std::string, std::size_t, std::less<>> index;
        for (std::size_t i = 0; i < out_.materials.size(); ++i)
            index.emplace(out_.materials[i].name, i);
        for (std::size_t i = 0; i < uses_.size(); ++i) {
            const auto it = index.find(uses_[i].name);
            object_description& d = out_.objects[i];
            if (it == index.end())
                fail(uses_[i].where, "unknown material " + quote(uses_[i].name) + " for " +
                                         d.kind + " " + quote(d.name) +
                                         " (no material block has that name)");
            d.material = it->second;
        }
    }

    scene_tokens lexed_;
    std::size_t next_ = 0;
    parse_options options_;
    std::filesystem::path base_dir_;
    scene_description out_;
    names materials_, objects_, lights_, cameras_;
    std::vector<material_use> uses_; ///< one per object, in order
};

} // namespace detail

inline scene_description parse_scene(std::string_view text, std::string file,
                                     parse_options options,
                                     const std::filesystem::path& base_dir) {
    return detail::scene_parser(text, std::move(file), options, base_dir).run();
}

inline scene_description read_scene_file(const std::filesystem::path& path,
                                         parse_options options) {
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
    return parse_scene(text, label, options, path.parent_path());
}

} // namespace photon
