#pragma once
/// \file
/// From a `scene_description` to a traceable `scene<Shapes...>`. Each primitive kind says how it
/// is built from its block through `shape_loader<S>` (spheres and planes here; meshes in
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
/// (an alternative of `object_geometry`), `kind` its block word, `load` builds the shape (and may
/// throw `parse_error` at the block's position).
template <class S>
struct shape_loader;

/// Spheres come from `sphere` blocks.
template <std::floating_point T, class A>
struct shape_loader<basic_sphere<T, A>> {
    using description = sphere_description;
    static constexpr std::string_view kind = block_grammar<description>::kind;
    static basic_sphere<T, A> load(const object_description& d) {
        const auto& g = std::get<description>(d.geometry);
        return {vec3<T>(g.center), static_cast<T>(g.radius)};
    }
};

/// Planes come from `plane` blocks.
template <std::floating_point T>
struct shape_loader<basic_plane<T>> {
    using description = plane_description;
    static constexpr std::string_view kind = block_grammar<description>::kind;
    static basic_plane<T> load(const object_description& d) {
        const auto& g = std::get<description>(d.geometry);
        return basic_plane<T>::through(vec3<T>(g.point), vec3<T>(g.normal));
    }
};

/// A shape kind the builder knows how to load.
template <class S>
concept loadable_shape = shape<S> && requires(const object_description& d) {
    typename shape_loader<S>::description;
    requires std::is_constructible_v<object_geometry, typename shape_loader<S>::description>;
    { shape_loader<S>::kind } -> std::convertible_to<std::string_view>;
    { shape_loader<S>::load(d) } -> std::same_as<S>;
};

namespace detail {
template <class Scene, class S>
bool try_load(Scene& out, const object_description& d) {
    static_assert(loadable_shape<S>,
                  "photon::make_scene: each shape kind of the scene must satisfy "
                  "photon::loadable_shape (specialise photon::shape_loader for it)");
    if (!std::holds_alternative<typename shape_loader<S>::description>(d.geometry)) return false;
    out.template add<S>(shape_loader<S>::load(d), static_cast<std::uint32_t>(d.material), d.name,
                        d.kind);
    return true;
}

template <class Scene, class... S>
bool load_object(Scene& out, const object_description& d, std::tuple<S...>*) {
    return (try_load<Scene, S>(out, d) || ...);
}
} // namespace detail

/// Builds a Scene (a `scene<Shapes...>`) from a description; the file's first camera is the
/// scene's view. Throws `parse_error` at the object's block when the scene type has no primitive
/// kind for it.
template <class Scene>
[[nodiscard]] Scene make_scene(const scene_description& description) {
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
