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

TEST_CASE("make_scene rejects a mesh block for a scene type without meshes", "[build][mesh]") {
    const auto d = photon::parse_scene("material m { }\nsphere s { material m }\n"
                                       "  mesh bunny { material m file bunny.off }\n",
                                       "meshy.txt");
    try {
        (void)photon::make_scene<scene_sp>(d);
        FAIL("no error");
    } catch (const photon::parse_error& e) {
        CHECK(e.where() == photon::text_position{"meshy.txt", 3, 3});
        CHECK(std::string(e.what()) ==
              "meshy.txt:3:3: this program's scene type has no 'mesh' primitive for object 'bunny'");
    }
}
