// Meshes in the photon tracer, under both policy bundles: caustic photons refract through a
// closed glass mesh, global photons play the roulette on opaque meshes, the mesh scene files
// load, and a tessellated airball glass sphere's caustic approaches the analytic sphere's.
#include "support.hpp"

#include <photon/photon.hpp>

using namespace photon;

namespace {

using mesh_scene = scene<sphere, plane, mesh>;

/// Centroid and spread (root mean square distance to the centroid) of some photons.
struct cloud {
    dvec3 centroid{0.0};
    double spread = 0.0;
    std::size_t count = 0;
};

template <class Storage>
cloud cloud_of(const Storage& photons, std::uint32_t surface = photon_t::no_surface) {
    cloud c;
    const auto wanted = [&](const auto& p) {
        return surface == photon_t::no_surface || p.surface() == surface;
    };
    for (const auto& p : photons)
        if (wanted(p)) {
            c.centroid += p.position();
            ++c.count;
        }
    if (c.count == 0) return c;
    c.centroid /= double(c.count);
    for (const auto& p : photons) {
        if (!wanted(p)) continue;
        const dvec3 d = p.position() - c.centroid;
        c.spread += glm::dot(d, d);
    }
    c.spread = std::sqrt(c.spread / double(c.count));
    return c;
}

tracer_options options_with_seed(std::uint64_t seed) {
    tracer_options o;
    o.seed = seed;
    return o;
}

material make_material(const std::string& name, double kd, double ks) {
    material m;
    m.name = name;
    m.diffuse = dvec3(kd);
    m.specular = dvec3(ks);
    return m;
}

// A light at (0, 5, 0) over a unit icosphere of the given material at the origin, above a
// floor y = -2 whose material makes every global photon stick (Kd = Ks = 0).
mesh_scene ball_over_floor(const material& ball, int subdivisions) {
    mesh_scene s;
    light l;
    l.name = "above";
    l.location = {0.0, 5.0, 0.0};
    l.emissivity = dvec3(1.0);
    s.add_light(l);
    const auto floor_material = s.add_material(make_material("sticky", 0.0, 0.0));
    const auto ball_material = s.add_material(ball);
    s.add(plane::through({0.0, -2.0, 0.0}, {0.0, 1.0, 0.0}), floor_material, "floor", "plane");
    s.add(mesh(make_icosphere<double>(subdivisions)), ball_material, "ball", "mesh");
    return s;
}

} // namespace

// A closed cube [-h, h]^3, faces counter-clockwise from outside.
indexed_mesh<double> cube(double h) {
    indexed_mesh<double> m;
    for (int i = 0; i < 8; ++i)
        m.vertices.push_back({i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h});
    m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                   {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
    return m;
}

TEMPLATE_TEST_CASE("photons through a closed glass cube come out parallel to how they went in",
                   "[mesh][trace]", spec_bundle, physical_bundle) {
    material glass = make_material("glass", 0.0, 0.0);
    glass.alpha = 0.9;
    glass.ior = 1.5;
    mesh_scene s = ball_over_floor(glass, 0);
    // Replace the ball by a cube, whose top and bottom faces are parallel. Straight down, both
    // conventions keep the photon on the axis. Slanted, Snell's law is undone on the way out (a
    // slab displaces a ray without turning it); the spec's sign-changed formula is not
    // reversible, so under it the photon only has to come out below.
    mesh_scene c;
    c.add_light(s.lights()[0]);
    for (const auto& m : s.materials()) c.add_material(m);
    c.add(plane::through({0.0, -2.0, 0.0}, {0.0, 1.0, 0.0}), 0, "floor", "plane");
    const mesh box(cube(0.8));
    REQUIRE(box.report().closed);
    REQUIRE_FALSE(box.report().flipped);
    c.add(box, 1, "cube", "mesh");
    photon_tracer<mesh_scene, TestType> tracer(c, options_with_seed(1));
    // Straight down the axis: lands straight below.
    photon_t p({0.0, 5.0, 0.0}, {0.0, -1.0, 0.0});
    REQUIRE(tracer.caustic(p, tracer.rng()) == path_end::stored);
    CHECK(p.surface() == 0);
    CHECK(p.position().y == Approx(-2.0));
    CHECK(std::hypot(p.position().x, p.position().z) < 1e-9);
    CHECK(p.direction() == dvec3(0.0, -1.0, 0.0));
    // Slanted through the top face and out of the bottom face: the same direction after.
    const dvec3 slant = glm::normalize(dvec3(0.05, -1.0, 0.02));
    photon_t q({0.0, 5.0, 0.0}, slant);
    REQUIRE(tracer.caustic(q, tracer.rng()) == path_end::stored);
    CHECK(q.surface() == 0);
    CHECK(q.direction().y < 0.0);
    if constexpr (std::is_same_v<TestType, physical_bundle>)
        CHECK(glm::length(q.direction() - slant) < 1e-12);
}

TEMPLATE_TEST_CASE("caustic photons refract through a closed glass mesh and stick on the floor "
                   "only",
                   "[mesh][trace]", spec_bundle, physical_bundle) {
    material glass = make_material("glass", 0.0, 0.0);
    glass.alpha = 0.9;
    glass.ior = 1.5;
    const mesh_scene s = ball_over_floor(glass, 3);
    photon_tracer<mesh_scene, TestType> tracer(s, options_with_seed(2));
    const auto r = tracer.shoot_caustic(2000);
    INFO(r.stats.note);
    REQUIRE(r.stats.stored == 2000);
    CHECK(r.stats.opaque_first_hit > 0); // photons that miss the ball and reach the floor first
    for (const auto& p : r.photons) {
        REQUIRE(p.surface() == 0);
        REQUIRE(p.position().y == Approx(-2.0));
    }
    // Glass focuses: the photons land closer to the axis than the ball's shadow (radius ~1.2
    // for a light 5 above a unit ball, 7 above the floor).
    const cloud c = cloud_of(r.photons);
    INFO("centroid " << c.centroid.x << " " << c.centroid.z << ", spread " << c.spread);
    CHECK(std::hypot(c.centroid.x, c.centroid.z) < 0.1);
}

TEMPLATE_TEST_CASE("global photons play the roulette on an opaque mesh", "[mesh][trace]",
                   spec_bundle, physical_bundle) {
    constexpr std::size_t n = 4000;
    SECTION("Kd = Ks = 0: every photon sticks where it first lands, on the ball too") {
        const mesh_scene s = ball_over_floor(make_material("sticky", 0.0, 0.0), 2);
        photon_tracer<mesh_scene, TestType> tracer(s, options_with_seed(3));
        const auto r = tracer.shoot_global(n);
        REQUIRE(r.stats.stored == n);
        std::size_t on_ball = 0;
        for (const auto& p : r.photons) {
            if (p.surface() != 1) continue;
            ++on_ball;
            // On the icosphere: between its faces' inner radius (~0.96 at 2 subdivisions) and 1,
            // and on its upper half, facing the light.
            const double radius = glm::length(p.position());
            REQUIRE(radius <= 1.0 + 1e-9);
            REQUIRE(radius > 0.95);
            REQUIRE(p.position().y > 0.0);
        }
        INFO(on_ball << " of " << n << " on the ball");
        CHECK(on_ball > 0);
        CHECK(r.stats.bounce_limit == 0); // nothing bounces
    }
    SECTION("Kd + Ks = 1: no photon sticks on the ball; they bounce to the floor") {
        const mesh_scene s = ball_over_floor(make_material("bouncy", 0.6, 0.4), 2);
        photon_tracer<mesh_scene, TestType> tracer(s, options_with_seed(4));
        const auto r = tracer.shoot_global(n);
        REQUIRE(r.stats.stored == n);
        std::size_t on_ball = 0;
        for (const auto& p : r.photons) on_ball += p.surface() == 1;
        CHECK(on_ball == 0);
    }
    SECTION("Kd = 0.5, Ks = 0: about half the photons that reach the ball stick there") {
        // Let a photon first hit the ball with probability b, the floor with probability f. On a
        // sticky ball the share of stored photons on it is b / (f + b). On the half ball it sticks
        // with probability 1/2, and a bounce reaches the (sticky) floor with some probability r
        // or escapes, so the share is (b/2) / (f + b (1 + r) / 2): between half the sticky share
        // and the sticky share, whatever r is. Those are the bounds, with 4 binomial standard
        // deviations of slack (sd <= sqrt(n / 4) = 32 stored photons).
        const mesh_scene sticky = ball_over_floor(make_material("sticky", 0.0, 0.0), 2);
        const mesh_scene half = ball_over_floor(make_material("half", 0.5, 0.0), 2);
        photon_tracer<mesh_scene, TestType> t1(sticky, options_with_seed(5));
        photon_tracer<mesh_scene, TestType> t2(half, options_with_seed(5));
        const auto r1 = t1.shoot_global(n);
        const auto r2 = t2.shoot_global(n);
        std::size_t a = 0, b = 0;
        for (const auto& p : r1.photons) a += p.surface() == 1;
        for (const auto& p : r2.photons) b += p.surface() == 1;
        INFO("sticky ball " << a << ", half ball " << b << " of " << n);
        // 4 binomial standard deviations of slack on each bound (sd <= sqrt(n / 4) = 32).
        CHECK(double(b) > 0.5 * double(a) - 4.0 * 32.0);
        CHECK(double(b) < double(a) + 4.0 * 32.0);
        CHECK(b > 0);
    }
}

TEST_CASE("the mesh scene files load and their glass meshes make caustics", "[mesh][trace]") {
    for (const char* name : {"glass-mesh-over-floor.txt", "airball-mesh.txt"}) {
        INFO(name);
        const auto d = read_scene_file<mesh_scene_grammar>(std::string(PHOTON_SCENES_DIR) + "/" + name);
        const auto s = make_scene<mesh_scene>(d);
        CHECK(mesh_warnings(s).empty());
        const auto meshes = s.objects<mesh>();
        REQUIRE(meshes.size() == 1);
        CHECK(meshes[0].size() == 1280);
        CHECK(meshes[0].report().closed);
        photon_tracer<mesh_scene, spec_bundle> tracer(s, options_with_seed(1));
        const auto r = tracer.shoot_caustic(1000);
        CHECK(r.stats.stored == 1000);
    }
}

TEST_CASE("tests/data/meshes/icosphere-3.off is make_icosphere(3)", "[mesh][trace]") {
    const auto file = read_mesh_file(std::string(PHOTON_TEST_DATA_DIR) + "/meshes/icosphere-3.off");
    const auto made = make_icosphere<double>(3);
    REQUIRE(file.triangles == made.triangles);
    REQUIRE(file.vertices.size() == made.vertices.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < made.vertices.size(); ++i)
        worst = std::max(worst, max_abs_component(file.vertices[i] - made.vertices[i]));
    CHECK(worst <= 0x1p-24); // read as floats: half a float ulp of a unit coordinate
}

namespace {

// airball with the glass sphere `vitreous` (centre (4, 2, -1), radius 2) replaced by an
// icosphere of the given subdivisions (-1: keep the analytic sphere), and its caustic cloud.
cloud airball_caustic(int subdivisions, std::size_t photons) {
    auto d = read_scene_file(std::string(PHOTON_SCENES_DIR) + "/airball.txt");
    std::size_t glass = 0;
    if (subdivisions >= 0) {
        const auto it = std::find_if(d.objects.begin(), d.objects.end(),
                                     [](const auto& o) { return o.name == "vitreous"; });
        REQUIRE(it != d.objects.end());
        glass = it->material;
        d.objects.erase(it);
    }
    auto s = make_scene<mesh_scene>(d);
    if (subdivisions >= 0)
        s.add(mesh(make_icosphere<double>(subdivisions, dvec3(4.0, 2.0, -1.0), 2.0)),
              static_cast<std::uint32_t>(glass), "vitreous", "mesh");
    photon_tracer<mesh_scene, spec_bundle> tracer(s, options_with_seed(1));
    const auto r = tracer.shoot_caustic(photons);
    REQUIRE(r.stats.stored == photons);
    const auto floor = std::find_if(s.surfaces().begin(), s.surfaces().end(),
                                    [](const auto& f) { return f.name == "floor"; });
    return cloud_of(r.photons, static_cast<std::uint32_t>(floor - s.surfaces().begin()));
}

} // namespace

TEST_CASE("airball's glass sphere as an icosphere: the caustic approaches the sphere's as the "
          "tessellation is refined",
          "[mesh][trace]") {
    // Same seed, spec bundle: the spec's caustic path draws no random number, so every scene
    // sees the same emitted directions, and the difference between two caustics is the geometry,
    // not sampling noise. The caustic compared is the focus on the floor (airball's caustic also
    // reaches the walls). The faceting error shrinks with the edge length, which halves with each
    // subdivision. Tolerance, chosen before measuring: the finest icosphere (20480 faces, edges
    // ~0.07 for radius 2) must put the centroid within 2% of the analytic caustic's spread from
    // the analytic centroid, and the spread within 2% of the analytic spread; the centroid error
    // must shrink with every subdivision from 1 to 5, and the spread error end below where it
    // starts (it changes sign on the way, so it is not monotone). Measured (seed 1, 20000
    // photons): centroid off by 2.4%, 1.9%, 0.56%, 0.12%, 0.04% of the spread at 1..5 subdivisions;
    // spread off by 0.74%, 0.82%, 0.05%, 0.14%, 0.02%.
    constexpr std::size_t photons = 20000;
    const cloud sphere_caustic = airball_caustic(-1, photons);
    std::vector<double> centroid_error, spread_error;
    for (int s = 1; s <= 5; ++s) {
        const cloud c = airball_caustic(s, photons);
        centroid_error.push_back(glm::length(c.centroid - sphere_caustic.centroid) /
                                 sphere_caustic.spread);
        spread_error.push_back(std::fabs(c.spread - sphere_caustic.spread) / sphere_caustic.spread);
        UNSCOPED_INFO(c.count << " on the floor; subdivisions " << s << " (" << 20 * (1 << (2 * s)) << " faces): centroid "
                                      << c.centroid.x << " " << c.centroid.y << " " << c.centroid.z
                                      << " (off by " << centroid_error.back()
                                      << " spreads), spread " << c.spread << " (off by "
                                      << spread_error.back() << ")");
    }
    UNSCOPED_INFO("sphere: centroid " << sphere_caustic.centroid.x << " " << sphere_caustic.centroid.y
                                      << " " << sphere_caustic.centroid.z << ", spread "
                                      << sphere_caustic.spread);
    for (std::size_t i = 1; i < centroid_error.size(); ++i)
        CHECK(centroid_error[i] < centroid_error[i - 1]);
    CHECK(centroid_error.back() < 0.02);
    CHECK(spread_error.back() < 0.02);
    CHECK(spread_error.back() < spread_error.front());
}
