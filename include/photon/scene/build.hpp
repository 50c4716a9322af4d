#pragma once
/// \file
/// From a scene description (`basic_scene_description<Objects...>`, what a reader of any
/// `scene_grammar` returns) to a traceable `scene<Shapes...>`. Each primitive kind says how it is
/// built from its block through `shape_loader<S>` (spheres and planes here; meshes in
/// `photon/mesh/loader.hpp`): the block's `description` type ties the loader to the block's
/// grammar (`block_grammar<description>`, beside each kind), which names the kind. An object whose
/// kind the scene type lacks is an error at its block.
#include <photon/core/parse_error.hpp>
#include <photon/scene/description.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>

#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>

namespace photon {

/// How a primitive kind is made from an object block: `description` is what the block reads into
/// (an object kind of a `scene_grammar`), `kind` its block word, `load(geometry, object)` builds
/// the shape from the block's values and what every object has (and may throw `parse_error` at
/// `object.where`).
template <class S>
struct shape_loader;

/// Spheres come from `sphere` blocks.
template <std::floating_point T, class A>
struct shape_loader<basic_sphere<T, A>> {
    using description = sphere_description;
    static constexpr std::string_view kind = block_grammar<description>::kind;
    static basic_sphere<T, A> load(const description& g, const object_header&) {
        return {vec3<T>(g.center), static_cast<T>(g.radius)};
    }
};

/// Planes come from `plane` blocks.
template <std::floating_point T>
struct shape_loader<basic_plane<T>> {
    using description = plane_description;
    static constexpr std::string_view kind = block_grammar<description>::kind;
    static basic_plane<T> load(const description& g, const object_header&) {
        return basic_plane<T>::through(vec3<T>(g.point), vec3<T>(g.normal));
    }
};

/// A shape kind the builder knows how to load.
template <class S>
concept loadable_shape = shape<S> && requires(const typename shape_loader<S>::description& g,
                                               const object_header& d) {
    requires readable_block<typename shape_loader<S>::description>;
    { shape_loader<S>::kind } -> std::convertible_to<std::string_view>;
    { shape_loader<S>::load(g, d) } -> std::same_as<S>;
};

namespace detail {
/// Adds `d` as an S if it is S's kind; a description without S's kind has no such objects.
template <class Scene, class S, class... Objects>
bool try_load(Scene& out, const basic_object_description<Objects...>& d) {
    static_assert(loadable_shape<S>,
                  "photon::make_scene: each shape kind of the scene must satisfy "
                  "photon::loadable_shape (specialise photon::shape_loader for it)");
    using D = typename shape_loader<S>::description;
    if constexpr ((std::is_same_v<D, Objects> || ...)) {
        const D* g = std::get_if<D>(&d.geometry);
        if (!g) return false;
        out.template add<S>(shape_loader<S>::load(*g, d), static_cast<std::uint32_t>(d.material),
                            d.name, d.kind);
        return true;
    } else {
        return false;
    }
}

template <class Scene, class... S, class... Objects>
bool load_object(Scene& out, const basic_object_description<Objects...>& d, std::tuple<S...>*) {
    return (try_load<Scene, S>(out, d) || ...);
}
} // namespace detail

/// Builds a Scene (a `scene<Shapes...>`) from a description read with any scene grammar; the
/// file's first camera is the scene's view. Throws `parse_error` at the object's block when the
/// scene type has no primitive kind for it.
template <class Scene, class... Objects>
[[nodiscard]] Scene make_scene(const basic_scene_description<Objects...>& description) {
    Scene out;
    for (const auto& m : description.materials) out.add_material(m);
    for (const auto& l : description.lights) out.add_light(l);
    if (!description.cameras.empty()) out.set_camera(description.cameras.front());
    for (const auto& d : description.objects) {
        if (!detail::load_object(out, d, static_cast<typename Scene::shape_types*>(nullptr)))
            throw parse_error(d.where, "this program's scene type has no '" + d.kind +
                                           "' primitive for object '" + d.name + "'");
    }
    return out;
}

} // namespace photon
