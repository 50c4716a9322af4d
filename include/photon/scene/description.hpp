#pragma once
/// \file
/// What a scene reader reads, and which block kinds it reads. `scene_grammar<Objects...>` is the
/// table of a reader's block kinds: camera, light and material, which every reader knows, then
/// its object kinds, each named by the value its block reads into (`block_grammar<V>`, beside the
/// kind). Its `description` is what the reader returns: `basic_scene_description<Objects...>`, a
/// scene file as read, before it is turned into a traceable `scene<...>` (scene/build.hpp).
/// A reader is opened to one more object kind by `Grammar::with<V>` (photon/mesh/grammar.hpp adds
/// `mesh` so); `core_scene_grammar` is the core reader's table: plane and sphere.
///
/// Conventions: names are resolved (every object's material exists) and values are checked; each
/// item keeps the position of its block so that later stages (loading a mesh file, a scene type
/// that lacks a primitive kind) can still report `file:line:column`. The kinds' order is the order
/// messages list them in.
#include <photon/core/parse_error.hpp>
#include <photon/scene/block_reader.hpp>
#include <photon/scene/camera.hpp>
#include <photon/scene/camera_grammar.hpp>
#include <photon/scene/material.hpp>
#include <photon/scene/material_grammar.hpp>
#include <photon/scene/plane_grammar.hpp>
#include <photon/scene/sphere_grammar.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <variant>
#include <vector>

namespace photon {

/// What every object block has, whatever its kind: its name, its block word, the index of its
/// material in the description's `materials`, and where its block starts.
struct object_header {
    std::string name;
    std::string kind; ///< its block word: `block_grammar<G>::kind` of its geometry G
    std::size_t material = 0;
    text_position where;
};

/// One named object of the scene and its geometry, one alternative per object kind of the reader.
template <class... Objects>
struct basic_object_description : object_header {
    std::variant<Objects...> geometry;
};

/// A whole scene file as a reader with the object kinds `Objects...` reads it. Objects keep the
/// order of the file.
template <class... Objects>
struct basic_scene_description {
    std::string file; ///< the label used in positions
    std::vector<camera> cameras;
    std::vector<light> lights;
    std::vector<material> materials;
    std::vector<basic_object_description<Objects...>> objects;
    std::vector<std::string> warnings; ///< lenient mode: what was skipped, each `file:line:col: ...`
};

namespace detail {
template <class... V>
consteval bool distinct_kinds() {
    constexpr std::string_view words[] = {block_grammar<V>::kind...};
    for (std::size_t i = 0; i < sizeof...(V); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (words[i] == words[j]) return false;
    return true;
}
} // namespace detail

/// The block kinds of a scene reader: camera, light, material and the object kinds `Objects...`
/// (each a value type V with a `block_grammar<V>`: scene/block_reader.hpp says what it has).
template <class... Objects>
struct scene_grammar {
    static_assert((readable_block<Objects> && ...),
                  "photon::scene_grammar: each object kind must satisfy photon::readable_block "
                  "(specialise photon::block_grammar for it)");
    static_assert(detail::distinct_kinds<camera, light, material, Objects...>(),
                  "photon::scene_grammar: two block kinds have the same word");

    /// Every block kind, in the order messages list them.
    using kinds = std::tuple<camera, light, material, Objects...>;
    /// An object block's geometry.
    using geometry = std::variant<Objects...>;
    /// An object block as read.
    using object = basic_object_description<Objects...>;
    /// What the reader returns.
    using description = basic_scene_description<Objects...>;
    /// This reader with more object kinds, listed after these.
    template <class... More>
    using with = scene_grammar<Objects..., More...>;
};

namespace detail {
template <class G>
inline constexpr bool is_scene_grammar = false;
template <class... Objects>
inline constexpr bool is_scene_grammar<scene_grammar<Objects...>> = true;
} // namespace detail

/// A reader's table of block kinds: some `scene_grammar<Objects...>`.
template <class G>
concept scene_grammar_type = detail::is_scene_grammar<G>;

/// The core reader's block kinds: camera, light, material, plane, sphere.
using core_scene_grammar = scene_grammar<plane_description, sphere_description>;

/// What the core reader returns.
using scene_description = core_scene_grammar::description;
/// An object block of the core reader.
using object_description = core_scene_grammar::object;
/// The geometry of a core object block: a plane or a sphere.
using object_geometry = core_scene_grammar::geometry;

} // namespace photon
