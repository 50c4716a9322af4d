#pragma once
/// \file
/// `walk`: the one path walk. It follows a photon through a scene from its current origin and
/// direction: at each hit it hands the event (path_event.hpp) to an event policy
/// (event_policy.hpp), which records what it wants and says whether and how the photon goes on.
/// The walk itself only ends a path that escapes (no hit: `path_end::escaped`) or that would make
/// its event number `max_bounce + 1` (`path_end::bounce_limit`): events 0..max_bounce happen.
/// On a scatter the photon restarts off the surface (`spawn_origin`, above the hit point's
/// rounding) in the policy's direction with the policy's power. On return the photon is as the
/// last event left it (stuck where the spec rule stuck it).
#include <photon/core/photon.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/event_policy.hpp>
#include <photon/trace/path_event.hpp>

namespace photon {

/// Walks photon `p` through `scene`, handing each hit to `policy`; starts in state `path` (its
/// bounce number included). Returns how the path ended.
template <class Scene, class Rng, class Policy, class Sink>
path_end walk(const Scene& scene, photon_t& p, Rng& rng, const Policy& policy, Sink& out, int max_bounce,
              path_state path = {}) {
    static_assert(traceable_scene<Scene>, "photon::walk: Scene must satisfy photon::traceable_scene");
    static_assert(event_policy<Policy, typename Scene::hit_type, Rng, Sink>,
                  "photon::walk: Policy must satisfy photon::event_policy");
    for (;; ++path.bounce) {
        if (path.bounce > max_bounce) return path_end::bounce_limit;
        const auto h = scene.closest_hit(p);
        if (!h) return path_end::escaped;
        const material& m = scene.material_at(*h);
        const event_step step = policy.at_event(path_event<typename Scene::hit_type>{*h, m, p, path}, rng, out);
        if (step.stops) return step.end;
        p.set_power(step.power);
        p.reset(spawn_origin(*h, step.direction), step.direction);
        path.distance += static_cast<double>(h->t);
        path.specular = path.specular && is_specular(step.kind);
    }
}

} // namespace photon
