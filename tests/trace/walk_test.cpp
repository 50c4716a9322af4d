// The one path walk with custom event policies, against paths computed by hand in tiny scenes:
// every event it hands over (point, arrival direction, power, bounce, path flags, distance), how
// it applies a scatter, and how it ends (escape, bounce limit, a policy's stop).
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>
#include <photon/trace/tracer.hpp>
#include <photon/trace/walk.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using photon::dvec3;
using scene_t = photon::scene<photon::sphere, photon::plane>;

namespace {

/// What the recording policy saw at one event.
struct seen {
    dvec3 point;
    dvec3 direction; // on arrival
    dvec3 power;     // on arrival
    std::uint32_t surface;
    int bounce;
    bool specular;
    double distance;
};

/// Records every event and goes on: a mirror bounce at half the power, alternately called specular
/// (even events) and diffuse (odd events), so the path flag has something to follow. Stops with
/// `absorbed` at event `stop_at`.
struct record_everything {
    int stop_at = 1000;

    template <class Hit, class Rng, class Sink>
    photon::event_step at_event(const photon::path_event<Hit>& e, Rng&, Sink& out) const {
        out.push_back(seen{dvec3(e.hit.point), e.photon.direction(), e.photon.power(), e.hit.surface, e.path.bounce,
                           e.path.specular, e.path.distance});
        if (e.path.bounce == stop_at) return photon::event_step::stop(photon::path_end::absorbed);
        const auto kind = e.path.bounce % 2 == 0 ? photon::scatter_kind::specular_reflection
                                                 : photon::scatter_kind::diffuse;
        return photon::event_step::scatter(photon::reflect(e.photon.direction(), dvec3(e.hit.normal)),
                                           e.photon.power() * 0.5, kind);
    }
};

photon::material matte() {
    photon::material m;
    m.diffuse = dvec3(0.5);
    return m;
}

/// A floor y = 0 (surface 0) and a ceiling y = 10 (surface 1), facing each other.
scene_t corridor() {
    scene_t s;
    const auto m = s.add_material(matte());
    s.add(photon::plane::through({0, 0, 0}, {0, 1, 0}), m, "floor", "plane");
    s.add(photon::plane::through({0, 10, 0}, {0, -1, 0}), m, "ceiling", "plane");
    s.add_light({"lamp", {0, 5, 0}, {1, 1, 1}});
    return s;
}

} // namespace

TEST_CASE("the walk hands every event to the policy, as computed by hand", "[walk]") {
    // From (0, 5, 0) along (1, -1, 0)/sqrt 2 between two mirrors 10 apart: hits at (5, 0, 0),
    // (15, 10, 0), (25, 0, 0), ... each after a segment of 5 sqrt 2, then 10 sqrt 2 each time.
    const scene_t s = corridor();
    const record_everything policy;
    const int max_bounce = 3;
    photon::photon_t p({0, 5, 0}, glm::normalize(dvec3(1, -1, 0)), dvec3(8.0));
    photon::spec_rand rng(1);
    std::vector<seen> events;
    const auto end = photon::walk(s, p, rng, policy, events, max_bounce);
    CHECK(end == photon::path_end::bounce_limit); // events 0..3 happened, the 5th would be bounce 4
    REQUIRE(events.size() == 4);
    const double r2 = std::sqrt(2.0);
    for (int k = 0; k < 4; ++k) {
        INFO("event " << k);
        const seen& e = events[std::size_t(k)];
        CHECK(e.bounce == k);
        CHECK(e.point.x == Approx(5.0 + 10.0 * k).margin(1e-9));
        CHECK(e.point.y == Approx(k % 2 == 0 ? 0.0 : 10.0).margin(1e-9));
        CHECK(e.point.z == 0.0);
        CHECK(e.surface == std::uint32_t(k % 2));
        // Arrival direction: down at the floor, up at the ceiling, always +x.
        CHECK(e.direction.x == Approx(1.0 / r2));
        CHECK(e.direction.y == Approx(k % 2 == 0 ? -1.0 / r2 : 1.0 / r2));
        // Power halves at each scatter: 8, 4, 2, 1.
        CHECK(e.power.x == 8.0 / double(1 << k));
        // Before event k: 5 sqrt 2 + (k - 1) 10 sqrt 2 travelled (0 at the first), less the spawn
        // margins (far below 1e-9 here).
        CHECK(e.distance == Approx(k == 0 ? 0.0 : r2 * (5.0 + 10.0 * (k - 1))).margin(1e-9));
        // Every event before was specular only while event 1 (called diffuse) is not behind.
        CHECK(e.specular == (k <= 1));
    }
}

TEST_CASE("the walk ends where the policy stops it, and on an escape", "[walk]") {
    const scene_t s = corridor();
    photon::spec_rand rng(1);
    // Stopped at event 1: the policy's reason, and the photon as the last scatter left it.
    std::vector<seen> events;
    photon::photon_t p({0, 5, 0}, glm::normalize(dvec3(1, -1, 0)), dvec3(8.0));
    CHECK(photon::walk(s, p, rng, record_everything{.stop_at = 1}, events, 5) == photon::path_end::absorbed);
    CHECK(events.size() == 2);
    CHECK(p.position().y == Approx(0.0).margin(1e-9)); // it left the floor and was stopped at the ceiling
    CHECK(p.power().x == 4.0);
    // Through the tracer's own walk (its max_bounce, 5): events 0..5.
    photon::photon_tracer<scene_t> tracer(s);
    events.clear();
    photon::photon_t q({0, 5, 0}, glm::normalize(dvec3(1, -1, 0)));
    CHECK(tracer.walk(q, tracer.rng(), record_everything{}, events) == photon::path_end::bounce_limit);
    CHECK(events.size() == 6);
    // max_bounce 0: only the direct hit.
    events.clear();
    photon::photon_t r({0, 5, 0}, {0, -1, 0});
    CHECK(photon::walk(s, r, rng, record_everything{}, events, 0) == photon::path_end::bounce_limit);
    CHECK(events.size() == 1);
    // Nothing in the way: no event at all.
    scene_t open;
    open.add(photon::plane::through({0, 0, 0}, {0, 1, 0}), open.add_material(matte()));
    events.clear();
    photon::photon_t up({0, 5, 0}, {0, 1, 0});
    CHECK(photon::walk(open, up, rng, record_everything{}, events, 5) == photon::path_end::escaped);
    CHECK(events.empty());
}

TEST_CASE("the spec rules are event policies over the walk", "[walk]") {
    // The tracer's caustic() and global() are the walk with caustic_policy() / global_policy() and
    // a sink that drops the record; with a vector sink the stuck photon is the record.
    const scene_t s = corridor();
    photon::photon_tracer<scene_t> tracer(s);
    static_assert(photon::event_policy<decltype(tracer.global_policy()), scene_t::hit_type, photon::spec_rand,
                                       std::vector<photon::photon_t>>);
    static_assert(photon::event_policy<decltype(tracer.caustic_policy()), scene_t::hit_type, photon::spec_rand,
                                       photon::no_records>);
    // Kd = 0.5, Ks = 0: a global photon sticks where the roulette draws r >= 0.5. Replay the draws.
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        INFO("seed " << seed);
        photon::spec_rand a(seed), b(seed);
        photon::photon_t p({0, 5, 0}, {0, -1, 0}), q = p;
        std::vector<photon::photon_t> records;
        const auto end = tracer.walk(p, a, tracer.global_policy(), records);
        const auto same = tracer.global(q, b);
        CHECK(end == same);
        CHECK(p == q);
        CHECK(records.size() == (end == photon::path_end::stored ? 1u : 0u));
        if (!records.empty()) CHECK(records.front() == p);
    }
    // An opaque first hit: the caustic rule discards it, recording nothing.
    std::vector<photon::photon_t> records;
    photon::photon_t p({0, 5, 0}, {0, -1, 0});
    CHECK(tracer.walk(p, tracer.rng(), tracer.caustic_policy(), records) == photon::path_end::opaque_first_hit);
    CHECK(records.empty());
}
