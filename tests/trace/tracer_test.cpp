// The tracer on small scenes whose outcome is known, under both bundles.
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/trace/tracer.hpp>

#include <catch2/catch.hpp>

#include <map>
#include <string>

using photon::dvec3;
using scene_t = photon::scene<photon::sphere, photon::plane>;

namespace {

photon::material glass(double ior) {
    photon::material m;
    m.name = "glass";
    m.alpha = 0.5;
    m.ior = ior;
    return m;
}

photon::material matte(double kd, double ks) {
    photon::material m;
    m.name = "matte";
    m.diffuse = dvec3(kd);
    m.specular = dvec3(ks);
    return m;
}

/// A glass sphere of radius 1 centred at (0, 2, 0) over the floor y = 0, a light at (0, 5, 0).
scene_t ball_over_floor(double ior) {
    scene_t s;
    const auto g = s.add_material(glass(ior));
    const auto f = s.add_material(matte(0.5, 0.0));
    s.add(photon::sphere{{0, 2, 0}, 1}, g, "ball", "sphere");
    s.add(photon::plane::through({0, 0, 0}, {0, 1, 0}), f, "floor", "plane");
    s.add_light({"lamp", {0, 5, 0}, {1, 1, 1}});
    return s;
}

} // namespace

TEMPLATE_TEST_CASE("a photon aimed through a sphere's centre sticks straight below it", "[tracer]",
                   photon::spec_bundle, photon::physical_bundle) {
    for (double ior : {1.000293, 1.5, 2.4}) {
        INFO("ior " << ior);
        const scene_t s = ball_over_floor(ior);
        photon::photon_tracer<scene_t, TestType> tracer(s);
        photon::photon_t p({0, 5, 0}, {0, -1, 0});
        const auto end = tracer.caustic(p, tracer.rng());
        REQUIRE(end == photon::path_end::stored);
        CHECK(p.position().x == 0.0);
        CHECK(p.position().y == 0.0);
        CHECK(p.position().z == 0.0);
        CHECK(p.direction() == dvec3(0, -1, 0));
        CHECK(p.surface() == 1u);
    }
}

TEST_CASE("an opaque first hit never yields a caustic photon", "[tracer]") {
    const scene_t s = ball_over_floor(1.5);
    photon::photon_tracer<scene_t> tracer(s);
    photon::photon_t p({0, 5, 0}, glm::normalize(dvec3(3, -1, 0))); // misses the ball, hits the floor
    const photon::photon_t before = p;
    CHECK(tracer.caustic(p, tracer.rng()) == photon::path_end::opaque_first_hit);
    CHECK(p == before);

    // A glass ball above the light and only a floor below: every path that sticks would have to
    // start at the floor, so nothing is ever stored, and emission gives up instead of looping.
    scene_t up;
    up.add(photon::sphere{{0, 8, 0}, 1}, up.add_material(glass(1.5)));
    up.add(photon::plane::through({0, 0, 0}, {0, 1, 0}), up.add_material(matte(0.5, 0.0)));
    up.add_light({"lamp", {0, 5, 0}, {1, 1, 1}});
    photon::photon_tracer<scene_t> t2(up, {.give_up_after = 20000});
    const auto r = t2.shoot_caustic(100);
    CHECK(r.stats.stored == 0);
    CHECK(r.stats.gave_up);
    CHECK(r.stats.emitted == 20000);
    CHECK(r.stats.opaque_first_hit > 0);
    CHECK(r.stats.escaped + r.stats.opaque_first_hit + r.stats.bounce_limit == 20000);
}

TEMPLATE_TEST_CASE("Kd = Ks = 0 absorbs every global photon at its first hit", "[tracer]",
                   photon::spec_bundle, photon::physical_bundle) {
    scene_t s;
    const auto black = s.add_material(matte(0.0, 0.0));
    s.add(photon::sphere{{0, 0, 0}, 3}, black, "shell", "sphere");
    s.add_light({"inside", {0.5, -1, 0.25}, {2, 1, 0.5}});
    photon::photon_tracer<scene_t, TestType> tracer(s, {.seed = 4});
    const auto r = tracer.shoot_global(5000);
    CHECK(r.stats.stored == 5000);
    CHECK(r.stats.emitted == 5000); // nothing lost: each photon stuck where it first landed
    dvec3 total(0.0);
    for (const auto& p : r.photons) {
        CHECK(glm::length(p.position()) == Approx(3.0));
        // The direction it arrived with points from the light to where it stuck.
        CHECK(glm::length(glm::normalize(p.position() - dvec3(0.5, -1, 0.25)) - p.direction()) < 1e-9);
        total += p.power();
    }
    if constexpr (std::is_same_v<TestType, photon::physical_bundle>) {
        // Power = light power / photons emitted, and all were stored: they add up to the light's.
        CHECK(total.x == Approx(2.0));
        CHECK(total.y == Approx(1.0));
        CHECK(total.z == Approx(0.5));
    } else {
        CHECK(total.x == Approx(5000 * 100.0)); // spec: (100, 100, 100) each
    }
}

TEST_CASE("a photon trapped in a mirror is discarded at the bounce limit", "[tracer]") {
    scene_t s;
    s.add(photon::sphere{{0, 0, 0}, 3}, s.add_material(matte(0.0, 1.0)));
    s.add_light({"inside", {0, 0, 0}, {1, 1, 1}});
    for (int max_bounce : {0, 1, 5}) {
        photon::photon_tracer<scene_t> tracer(s, {.max_bounce = max_bounce, .give_up_after = 1000});
        const auto r = tracer.shoot_global(10);
        CHECK(r.stats.stored == 0);
        CHECK(r.stats.bounce_limit == 1000);
        CHECK(r.stats.gave_up);
    }
}

TEST_CASE("photons that hit nothing escape", "[tracer]") {
    scene_t s;
    s.add(photon::plane::through({0, -1, 0}, {0, 1, 0}), s.add_material(matte(0.0, 0.0)));
    s.add_light({"lamp", {0, 0, 0}, {1, 1, 1}});
    photon::photon_tracer<scene_t, photon::physical_bundle> tracer(s, {.seed = 2});
    const auto r = tracer.shoot_global(2000);
    CHECK(r.stats.stored == 2000);
    // Uniform emission: half the directions go up and escape. 3-sigma band of a binomial(n, 1/2):
    // a two-sided level of 0.27% with this fixed seed (a sanity check outside the conformance
    // plan's family; tests/conformance tests the sampler's law itself). A sampler that sent even
    // 53% of photons up would leave the band (n is ~4,000 emitted: 3 sigma is ~2.4% of n).
    const double n = double(r.stats.emitted);
    CHECK(std::abs(double(r.stats.escaped) - n / 2) < 3 * std::sqrt(n / 4));
}

TEST_CASE("a scene with no transmissive object skips the caustic pass with a note", "[tracer]") {
    scene_t s;
    s.add(photon::plane::through({0, -1, 0}, {0, 1, 0}), s.add_material(matte(0.5, 0.0)));
    s.add_light({"lamp", {0, 0, 0}, {1, 1, 1}});
    photon::photon_tracer<scene_t> tracer(s);
    const auto r = tracer.shoot({.caustic = 100, .global = 100});
    CHECK(r.caustic.stats.skipped);
    CHECK(r.caustic.stats.emitted == 0);
    CHECK_THAT(r.caustic.stats.note, Catch::Contains("no transmissive object"));
    CHECK(r.global.stats.stored == 100);
}

TEST_CASE("a scene with no light emits nothing and says so", "[tracer]") {
    scene_t s;
    s.add(photon::plane::through({0, -1, 0}, {0, 1, 0}), s.add_material(matte(0.5, 0.0)));
    photon::photon_tracer<scene_t> tracer(s);
    const auto r = tracer.shoot_global(100);
    CHECK(r.stats.skipped);
    CHECK_THAT(r.stats.note, Catch::Contains("no light"));
}

TEST_CASE("the spec flux shares photons equally among lights, the physical one by power", "[tracer]") {
    std::vector<photon::light> lights{{"a", {}, {1, 1, 1}}, {"b", {}, {3, 3, 3}}, {"c", {}, {0, 0, 0}}};
    CHECK(photon::spec_flux{}.shares(lights, 10) == std::vector<std::size_t>{4, 3, 3});
    CHECK(photon::physical_flux{}.shares(lights, 10) == std::vector<std::size_t>{3, 7, 0});
    CHECK(photon::physical_flux{}.shares(lights, 0) == std::vector<std::size_t>{0, 0, 0});
}

TEST_CASE("the same seed gives the same photons, another seed others", "[tracer]") {
    const scene_t s = ball_over_floor(1.5);
    photon::photon_tracer<scene_t> a(s, {.seed = 9}), b(s, {.seed = 9}), c(s, {.seed = 10});
    const auto ra = a.shoot({500, 500}), rb = b.shoot({500, 500}), rc = c.shoot({500, 500});
    CHECK(std::equal(ra.caustic.photons.begin(), ra.caustic.photons.end(), rb.caustic.photons.begin()));
    CHECK(std::equal(ra.global.photons.begin(), ra.global.photons.end(), rb.global.photons.begin()));
    CHECK_FALSE(ra.global.photons[0] == rc.global.photons[0]);
}

TEST_CASE("the spec run draws from one srand(seed) sequence: emission, then the path", "[tracer]") {
    // Replay by hand: each emitted photon takes two rand() values for its direction (the caustic
    // path draws none), so emitting with a fresh spec_rand(21) must give the same stored photons.
    const scene_t s = ball_over_floor(1.5);
    photon::photon_tracer<scene_t> tracer(s, {.seed = 21});
    const auto r = tracer.shoot_caustic(20);
    REQUIRE(r.stats.stored == 20);
    photon::spec_rand replay(21);
    std::vector<photon::photon_t> replayed;
    for (std::uint64_t i = 0; i < r.stats.emitted; ++i) {
        photon::photon_t p({0, 5, 0}, glm::normalize(photon::genrand_hemisphere(replay)));
        if (tracer.caustic(p, replay) == photon::path_end::stored) replayed.push_back(p);
    }
    REQUIRE(replayed.size() == 20);
    CHECK(std::equal(replayed.begin(), replayed.end(), r.photons.begin()));
}

TEST_CASE("airball: global photons stick only on the green wall and the floor", "[tracer][airball]") {
    // Kd + Ks = 1 on the red, blue and glass spheres and the yellow wall: the roulette never
    // stops a photon there. The green wall and the floor have Kd = Ks = 0.
    const auto scene = photon::make_scene<scene_t>(photon::read_scene_file(PHOTON_SCENES_DIR "/airball.txt"));
    photon::photon_tracer<scene_t> tracer(scene, {.seed = 1});
    const auto r = tracer.shoot_global(20000);
    REQUIRE(r.stats.stored == 20000);
    std::map<std::string, std::size_t> per_surface;
    for (const auto& p : r.photons) ++per_surface[scene.surfaces()[p.surface()].name];
    CHECK(per_surface.size() == 2);
    CHECK(per_surface["leftwall"] + per_surface["floor"] == 20000);
    CHECK(per_surface["leftwall"] > 0);
    CHECK(per_surface["floor"] > 0);
}
