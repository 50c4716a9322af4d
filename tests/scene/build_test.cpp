// From a scene description to a traceable scene<sphere, plane> (photon/scene/build.hpp).
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

using photon::dvec3;
using scene_sp = photon::scene<photon::sphere, photon::plane>;

TEST_CASE("make_scene builds airball as scene<sphere, plane>", "[build][airball]") {
    const auto d = photon::read_scene_file(std::filesystem::path(PHOTON_SCENES_DIR) / "airball.txt");
    const auto s = photon::make_scene<scene_sp>(d);
    CHECK(s.materials().size() == 6);
    CHECK(s.lights().size() == 1);
    REQUIRE(s.view().has_value());
    CHECK(s.view()->name == "cam1");
    REQUIRE(s.surfaces().size() == 6);
    for (std::size_t i = 0; i < 6; ++i) {
        INFO("object " << i);
        CHECK(s.surfaces()[i].name == d.objects[i].name);
        CHECK(s.surfaces()[i].kind == d.objects[i].kind);
        CHECK(s.surfaces()[i].material == d.objects[i].material);
    }
    const auto spheres = s.objects<photon::sphere>();
    REQUIRE(spheres.size() == 3);
    CHECK(spheres[2].center == dvec3(4, 2, -1));
    CHECK(spheres[2].radius == 2.0);
    const auto planes = s.objects<photon::plane>();
    REQUIRE(planes.size() == 3);
    CHECK(glm::length(planes[0].normal) == Approx(1.0));
    CHECK(planes[2].normal == dvec3(0, 1, 0));
    CHECK(planes[2].distance == Approx(-0.2)); // the floor y = -0.2
    CHECK(s.has_transmissive());

    // From the eye toward the transparent sphere's centre, the first thing hit is that sphere.
    const dvec3 eye(4, 3, 6);
    const photon::ray_t ray(eye, glm::normalize(dvec3(4, 2, -1) - eye));
    const auto hit = s.closest_hit(ray);
    REQUIRE(hit.has_value());
    CHECK(s.surfaces()[hit->surface].name == "vitreous");
    CHECK(s.material_at(*hit).name == "cyan");
}

TEST_CASE("the core reader refuses a mesh block before make_scene sees it", "[build][mesh]") {
    // `mesh` is the mesh extension's block kind (photon/mesh/grammar.hpp): the core reader does not
    // know it. make_scene's own refusal of a kind the scene type lacks: grammar_test.cpp (a kind
    // of the test's own) and tests/mesh/test_loader.cpp (a mesh).
    try {
        (void)photon::parse_scene("material m { }\nsphere s { material m }\n"
                                  "  mesh bunny { material m file bunny.off }\n",
                                  "meshy.txt");
        FAIL("no error");
    } catch (const photon::parse_error& e) {
        CHECK(e.where() == photon::text_position{"meshy.txt", 3, 3});
        CHECK(std::string(e.what()) == "meshy.txt:3:3: unknown block kind 'mesh' (expected camera, "
                                       "light, material, plane or sphere)");
    }
}

namespace {
/// A plane that reports only whole hits (no hit_distance / hit_at), like a mesh.
struct whole_hit_plane {
    using scalar = double;
    photon::plane plane;
    [[nodiscard]] std::optional<photon::surface_hit<double>> intersect(const photon::ray_t& r, double t_min,
                                                                       double t_max) const noexcept {
        return plane.intersect(r, t_min, t_max);
    }
};
} // namespace

TEST_CASE("closest_hit picks the nearest of split and whole hits, in either order", "[scene]") {
    static_assert(photon::split_hit_shape<photon::sphere> && photon::split_hit_shape<photon::plane>);
    static_assert(!photon::split_hit_shape<whole_hit_plane>);
    // A sphere of radius 1 at z = -5 and a plane z = -z0, in both tuple orders.
    for (double z0 : {2.0, 8.0}) {
        INFO("plane at z = -" << z0);
        photon::scene<photon::sphere, whole_hit_plane> a;
        photon::scene<whole_hit_plane, photon::sphere> b;
        const whole_hit_plane wall{photon::plane::through({0, 0, -z0}, {0, 0, 1})};
        a.add(photon::sphere{{0, 0, -5}, 1}, 0);
        a.add(wall, 0);
        b.add(wall, 0);
        b.add(photon::sphere{{0, 0, -5}, 1}, 0);
        const photon::ray_t r({0, 0, 0}, {0, 0, -1});
        const auto ha = a.closest_hit(r), hb = b.closest_hit(r);
        REQUIRE(ha);
        REQUIRE(hb);
        const double nearest = std::min(z0, 4.0);
        CHECK(ha->t == Approx(nearest));
        CHECK(hb->t == Approx(nearest));
        CHECK(ha->surface == (z0 < 4.0 ? 1u : 0u)); // a: the sphere was added first
        CHECK(hb->surface == (z0 < 4.0 ? 0u : 1u));
        CHECK(ha->point.z == Approx(-nearest));
        CHECK(hb->normal.z == Approx(1.0)); // the plane's normal and the sphere's near side alike
    }
}
