#pragma once
/// \file
/// `scene<Shapes...>`: the lights, materials, camera and objects a tracer sees. It holds one
/// `std::vector` per primitive kind it is given and nothing else: `scene<sphere, plane>` has no
/// mesh code in it. The closest-hit query loops over each kind in turn, dispatched statically.
#include <photon/scene/camera.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/material.hpp>
#include <photon/scene/shape.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

namespace photon {

/// What the scene knows of one object besides its geometry.
struct surface_info {
    std::string name;
    std::string kind;            ///< "sphere", "plane", "mesh", ...
    std::uint32_t material = 0;  ///< index into `scene::materials()`
};

/// A traceable scene made of the primitive kinds `Shapes...` (each a `photon::shape`, all of one
/// scalar type).
template <shape... Shapes>
class scene {
    static_assert(sizeof...(Shapes) > 0, "photon::scene needs at least one shape kind");

public:
    using scalar = std::common_type_t<typename Shapes::scalar...>;
    static_assert((std::is_same_v<scalar, typename Shapes::scalar> && ...),
                  "photon::scene: all shape kinds must have the same scalar type");
    using ray_type = basic_ray<scalar>;
    using hit_type = scene_hit<scalar>;
    /// The primitive kinds, as a type list.
    using shape_types = std::tuple<Shapes...>;

    /// True when the scene type has the primitive kind S.
    template <class S>
    static constexpr bool has_kind = (std::is_same_v<S, Shapes> || ...);

    /// Adds a material; returns its index.
    std::uint32_t add_material(material m) {
        materials_.push_back(std::move(m));
        return static_cast<std::uint32_t>(materials_.size() - 1);
    }
    /// Adds a light.
    void add_light(light l) { lights_.push_back(std::move(l)); }
    /// Sets the camera.
    void set_camera(const camera& c) { camera_ = c; }

    /// Adds an object of kind S with the given material; returns its surface index.
    template <class S>
        requires has_kind<S>
    std::uint32_t add(S shape, std::uint32_t material_index, std::string name = {},
                      std::string kind = {}) {
        const auto surface = static_cast<std::uint32_t>(surfaces_.size());
        surfaces_.push_back({std::move(name), std::move(kind), material_index});
        std::get<std::vector<entry<S>>>(shapes_).push_back({std::move(shape), surface});
        return surface;
    }

    /// The nearest hit with t_min < t < t_max over every object. Shapes that split their hit
    /// (`split_hit_shape`: spheres, planes) are tested for t alone and only the winner's hit is
    /// built; others report whole hits.
    [[nodiscard]] std::optional<hit_type>
    closest_hit(const ray_type& ray, scalar t_min = scalar(0),
                scalar t_max = std::numeric_limits<scalar>::infinity()) const noexcept {
        std::optional<hit_type> best;       // the winner so far, when it reported a whole hit
        const void* split_winner = nullptr; // the winner so far, when it reported only its t
        hit_type (*build)(const void*, const ray_type&, scalar) = nullptr;
        std::apply(
            [&](const auto&... kinds) {
                (
                    [&](const auto& entries) {
                        using entry_type = typename std::decay_t<decltype(entries)>::value_type;
                        using S = decltype(entry_type::shape);
                        for (const auto& e : entries) {
                            if constexpr (split_hit_shape<S>) {
                                if (const auto t = e.shape.hit_distance(ray, t_min, t_max)) {
                                    t_max = *t;
                                    split_winner = &e;
                                    build = &build_split_hit<S>;
                                }
                            } else if (auto h = e.shape.intersect(ray, t_min, t_max)) {
                                t_max = h->t;
                                best = hit_type{*h, e.surface};
                                split_winner = nullptr;
                            }
                        }
                    }(kinds),
                    ...);
            },
            shapes_);
        if (split_winner) return build(split_winner, ray, t_max);
        return best;
    }

    /// The material of a hit.
    [[nodiscard]] const material& material_at(const hit_type& h) const noexcept {
        return materials_[surfaces_[h.surface].material];
    }

    /// True when some object has a transmissive material (otherwise no caustic photon can exist).
    [[nodiscard]] bool has_transmissive() const noexcept {
        for (const auto& s : surfaces_)
            if (materials_[s.material].transmissive()) return true;
        return false;
    }

    [[nodiscard]] const std::vector<material>& materials() const noexcept { return materials_; }
    [[nodiscard]] const std::vector<light>& lights() const noexcept { return lights_; }
    [[nodiscard]] const std::vector<surface_info>& surfaces() const noexcept { return surfaces_; }
    [[nodiscard]] const std::optional<camera>& view() const noexcept { return camera_; }

    /// The objects of kind S, in the order they were added.
    template <class S>
        requires has_kind<S>
    [[nodiscard]] std::vector<S> objects() const {
        std::vector<S> out;
        for (const auto& e : std::get<std::vector<entry<S>>>(shapes_)) out.push_back(e.shape);
        return out;
    }

    /// Calls f(shape, surface_index) for every object of every kind.
    template <class F>
    void for_each_object(F&& f) const {
        std::apply([&](const auto&... kinds) { ((for_entries(kinds, f)), ...); }, shapes_);
    }

private:
    template <class S>
    struct entry {
        S shape;
        std::uint32_t surface;
    };

    template <class S>
    static hit_type build_split_hit(const void* winner, const ray_type& ray, scalar t) noexcept {
        const auto& e = *static_cast<const entry<S>*>(winner);
        return hit_type{e.shape.hit_at(ray, t), e.surface};
    }

    template <class Entries, class F>
    static void for_entries(const Entries& entries, F& f) {
        for (const auto& e : entries) f(e.shape, e.surface);
    }

    std::tuple<std::vector<entry<Shapes>>...> shapes_;
    std::vector<material> materials_;
    std::vector<light> lights_;
    std::vector<surface_info> surfaces_;
    std::optional<camera> camera_;
};

} // namespace photon
