#pragma once
/// \file
/// The known mistakes photon-check can simulate with the library's own tracer, to explain a
/// failure away: once a mistake is named against the spec run, the other signatures are measured
/// again against a reference that makes that mistake too (check.cpp). Three of the six, each a
/// policy or a scene wrapper over the spec tracer's one path walk:
/// - photons emitted downward only: the spec directions with every emitted y made -|y|;
/// - plane hits in front of the image plane (z > 0) ignored: planes invisible where z > 0;
/// - a reflect() that returns the negated mirror direction: an event policy around the spec rule.
/// Directions point the way the photon travels; the scene's conventions are the wrapped scene's.
#include <photon/random/directions.hpp>
#include <photon/random/uniform_random_source.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/trace/event_policy.hpp>
#include <photon/trace/path_event.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

namespace photon::check {

/// The spec directions, every emitted photon forced downward (y = -|y|); bounces unchanged.
struct downward_emission {
    template <uniform_random_source Rng>
    [[nodiscard]] dvec3 emit(Rng& rng) const {
        dvec3 d = glm::normalize(genrand_hemisphere(rng));
        d.y = -std::fabs(d.y);
        return d;
    }
    template <uniform_random_source Rng>
    [[nodiscard]] dvec3 diffuse(Rng& rng, const dvec3&, const dvec3&) const {
        return glm::normalize(genrand_hemisphere(rng));
    }
};

/// A scene whose planes are invisible where z > 0 (spheres unchanged).
template <class Scene>
class front_blind {
public:
    using scalar = typename Scene::scalar;
    using ray_type = typename Scene::ray_type;
    using hit_type = typename Scene::hit_type;

    explicit front_blind(const Scene& s) : scene_(&s) {}

    [[nodiscard]] std::optional<hit_type>
    closest_hit(const ray_type& ray, scalar t_min = scalar(0),
                scalar t_max = std::numeric_limits<scalar>::infinity()) const noexcept {
        std::optional<hit_type> best;
        scene_->for_each_object([&](const auto& shape, std::uint32_t surface) {
            auto h = shape.intersect(ray, t_min, t_max);
            if (!h) return;
            if constexpr (std::is_same_v<std::decay_t<decltype(shape)>, plane>)
                if (h->point.z > 0.0) return;
            t_max = h->t;
            best = hit_type{*h, surface};
        });
        return best;
    }
    [[nodiscard]] const material& material_at(const hit_type& h) const noexcept { return scene_->material_at(h); }
    [[nodiscard]] const std::vector<light>& lights() const noexcept { return scene_->lights(); }
    [[nodiscard]] bool has_transmissive() const noexcept { return scene_->has_transmissive(); }

private:
    const Scene* scene_;
};

/// The event policy `Inner` (a spec rule), with every mirror bounce (and total internal reflection)
/// leaving in the negated direction -(u - 2 (u.n) n), as a reflect() with the wrong sign does.
template <class Inner>
struct negated_reflect_events {
    Inner inner;

    template <class Hit, class Rng, class Sink>
    [[nodiscard]] event_step at_event(const path_event<Hit>& e, Rng& rng, Sink& out) const {
        event_step step = inner.at_event(e, rng, out);
        if (!step.stops && step.kind == scatter_kind::specular_reflection) step.direction = -step.direction;
        return step;
    }
};

} // namespace photon::check
