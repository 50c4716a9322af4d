// The scene reader on well-formed input: every attribute of every kind, number forms, comments,
// defaults, late materials and the shipped scene files. (The `mesh` block is the mesh extension's:
// tests/mesh/test_grammar.cpp.)
#include <photon/scene/parser.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <variant>

using photon::dvec3;
using photon::parse_scene;

namespace {

const photon::sphere_description& sphere_of(const photon::object_description& d) {
    return std::get<photon::sphere_description>(d.geometry);
}
const photon::plane_description& plane_of(const photon::object_description& d) {
    return std::get<photon::plane_description>(d.geometry);
}

std::filesystem::path scene_path(const char* name) {
    return std::filesystem::path(PHOTON_SCENES_DIR) / name;
}

} // namespace

TEST_CASE("every attribute of every block kind is read", "[parser]") {
    const auto s = parse_scene(R"(
camera cam { pixeldim 320 200 worlddim 4 2.5 viewpoint 1 2 3 }
light lamp { location -1 2 -3 emissivity 0.5 0.25 2 }
material m { ambient 1 2 3 diffuse .1 .2 .3 specular .4 .5 .6 alpha .7 ior 1.33 }
sphere ball { material m center 1 -2 -3 radius 0.5 }
plane ground { material m normal 0 2 0 point 0 -1 0 }
)");
    REQUIRE(s.file == "<string>");
    REQUIRE(s.cameras.size() == 1);
    const auto& c = s.cameras[0];
    CHECK(c.name == "cam");
    CHECK(c.width == 320);
    CHECK(c.height == 200);
    CHECK(c.world_width == 4.0);
    CHECK(c.world_height == 2.5);
    CHECK(c.viewpoint == dvec3(1, 2, 3));

    REQUIRE(s.lights.size() == 1);
    CHECK(s.lights[0].name == "lamp");
    CHECK(s.lights[0].location == dvec3(-1, 2, -3));
    CHECK(s.lights[0].emissivity == dvec3(0.5, 0.25, 2));

    REQUIRE(s.materials.size() == 1);
    const auto& m = s.materials[0];
    CHECK(m.name == "m");
    CHECK(m.ambient == dvec3(1, 2, 3));
    CHECK(m.diffuse == dvec3(0.1, 0.2, 0.3));
    CHECK(m.specular == dvec3(0.4, 0.5, 0.6));
    CHECK(m.alpha == 0.7);
    CHECK(m.ior == 1.33);

    REQUIRE(s.objects.size() == 2);
    CHECK(s.objects[0].name == "ball");
    CHECK(s.objects[0].kind == "sphere");
    CHECK(s.objects[0].material == 0);
    CHECK(sphere_of(s.objects[0]).center == dvec3(1, -2, -3));
    CHECK(sphere_of(s.objects[0]).radius == 0.5);
    CHECK(s.objects[1].kind == "plane");
    CHECK(plane_of(s.objects[1]).normal == dvec3(0, 2, 0)); // as written, not normalised
    CHECK(plane_of(s.objects[1]).point == dvec3(0, -1, 0));
    CHECK(s.warnings.empty());
}

TEST_CASE("unset values take their documented defaults", "[parser]") {
    const auto s = parse_scene("camera c { } light l { } material m { } sphere s { material m } "
                               "plane p { material m }");
    const photon::camera c = s.cameras.at(0);
    CHECK(c.width == 640);
    CHECK(c.height == 480);
    CHECK(c.world_width == 8.0);
    CHECK(c.world_height == 6.0);
    CHECK(c.viewpoint == dvec3(4, 3, 6));
    CHECK(s.lights.at(0).location == dvec3(0));
    CHECK(s.lights.at(0).emissivity == dvec3(0));
    const auto& m = s.materials.at(0);
    CHECK(m.ambient == dvec3(0));
    CHECK(m.diffuse == dvec3(0));
    CHECK(m.specular == dvec3(0));
    CHECK(m.alpha == 0.0);
    CHECK(m.ior == 1.0);
    CHECK_FALSE(m.transmissive());
    CHECK(sphere_of(s.objects.at(0)).center == dvec3(0));
    CHECK(sphere_of(s.objects.at(0)).radius == 1.0);
    CHECK(plane_of(s.objects.at(1)).normal == dvec3(0, 1, 0));
    CHECK(plane_of(s.objects.at(1)).point == dvec3(0));
}

TEST_CASE("numbers may be written in every decimal form", "[parser]") {
    const auto [text, value] = GENERATE(table<const char*, double>({
        {".7", 0.7}, {"-0.2", -0.2}, {"1e-3", 1e-3}, {"+2", 2.0}, {"1E3", 1000.0},
        {"-.5", -0.5}, {"5.", 5.0}, {"0", 0.0}, {"-0", -0.0}, {"+.25e+1", 2.5},
        {"007", 7.0}, {"1.000293", 1.000293}, {"2e-320", 2e-320}}));
    INFO("number " << text);
    const auto s = parse_scene(std::string("light l { location ") + text + " 0 0 }");
    CHECK(s.lights.at(0).location.x == value);
}

TEST_CASE("comments run from # to the end of the line", "[parser]") {
    const auto s = parse_scene("# a scene\n"
                               "material m # the only material\n"
                               "{ ambient 1 # red\n 2 3 }\n"
                               "sphere s { material m radius 2#big\n}\n"
                               "# the end, with no newline");
    CHECK(s.materials.at(0).ambient == dvec3(1, 2, 3));
    CHECK(sphere_of(s.objects.at(0)).radius == 2.0);
    CHECK(s.objects.at(0).where == photon::text_position{"<string>", 5, 1});
}

TEST_CASE("braces need no spaces, and tabs and CRLF are whitespace", "[parser]") {
    const auto s = parse_scene("material m{diffuse 1 1 1}\r\n\tsphere s{material m}\r\n");
    CHECK(s.materials.at(0).diffuse == dvec3(1));
    REQUIRE(s.objects.size() == 1);
    CHECK(s.objects[0].where == photon::text_position{"<string>", 2, 2});
}

TEST_CASE("blocks are positioned at their kind word and keep file order", "[parser]") {
    const auto s = parse_scene("  plane a { material m }\n"
                               "material m { }\n"
                               "\n"
                               "    sphere b\n{ material m }\n",
                               "scene.txt");
    REQUIRE(s.objects.size() == 2);
    CHECK(s.objects[0].name == "a");
    CHECK(s.objects[0].where == photon::text_position{"scene.txt", 1, 3});
    CHECK(s.objects[1].name == "b");
    CHECK(s.objects[1].where == photon::text_position{"scene.txt", 4, 5});
    CHECK(s.file == "scene.txt");
}

TEST_CASE("a material may be defined after its first use", "[parser]") {
    const auto s = parse_scene("sphere s { material late } material early { } plane p { material "
                               "early } material late { diffuse 1 0 0 }");
    REQUIRE(s.materials.size() == 2);
    CHECK(s.materials[0].name == "early");
    CHECK(s.materials[1].name == "late");
    CHECK(s.objects.at(0).material == 1);
    CHECK(s.objects.at(1).material == 0);
}

TEST_CASE("values the spec allows: colours above 1, negatives, several cameras and lights",
          "[parser]") {
    const auto s = parse_scene("material m { ambient 0 5 0 diffuse -1 2 3 specular 7 7 7 ior -2 }"
                               "camera a { } camera b { pixeldim 2 2 } light x { } light y { }"
                               "material glass { alpha .5 }");
    CHECK(s.materials.at(0).ambient == dvec3(0, 5, 0));
    CHECK(s.materials.at(0).diffuse == dvec3(-1, 2, 3));
    CHECK(s.materials.at(0).ior == -2.0); // not transmissive: the ior is never used
    CHECK(s.materials.at(1).ior == 1.0);  // transmissive with the unset ior is fine
    REQUIRE(s.cameras.size() == 2);
    CHECK(s.cameras[1].width == 2);
    CHECK(s.cameras[1].height == 2);
    CHECK(s.lights.size() == 2);
}

TEST_CASE("names live in separate namespaces for materials, objects, lights and cameras",
          "[parser]") {
    const auto s = parse_scene("material x { } sphere x { material x } light x { } camera x { }");
    CHECK(s.materials.size() == 1);
    CHECK(s.objects.size() == 1);
    CHECK(s.lights.size() == 1);
    CHECK(s.cameras.size() == 1);
}

TEST_CASE("pixeldim takes integer values in any number form", "[parser]") {
    const auto s = parse_scene("camera c { pixeldim 6.4e2 +480.0 }");
    CHECK(s.cameras.at(0).width == 640);
    CHECK(s.cameras.at(0).height == 480);
}

TEST_CASE("an attribute given twice keeps its last value", "[parser]") {
    const auto s = parse_scene("material a { } material b { } sphere s { material a radius 1 "
                               "radius 3 material b }");
    CHECK(sphere_of(s.objects.at(0)).radius == 3.0);
    CHECK(s.objects.at(0).material == 1);
}

TEST_CASE("airball loads with the assignment's counts and values", "[parser][airball]") {
    const auto path = scene_path("airball.txt");
    const auto s = photon::read_scene_file(path);
    const std::string label = path.string();
    CHECK(s.file == label);
    CHECK(s.warnings.empty());

    REQUIRE(s.cameras.size() == 1);
    CHECK(s.cameras[0].name == "cam1");
    CHECK(s.cameras[0].width == 640);
    CHECK(s.cameras[0].height == 480);
    CHECK(s.cameras[0].world_width == 8.0);
    CHECK(s.cameras[0].world_height == 6.0);
    CHECK(s.cameras[0].viewpoint == dvec3(4, 3, 6));

    REQUIRE(s.lights.size() == 1);
    CHECK(s.lights[0].name == "topright");
    CHECK(s.lights[0].location == dvec3(4, 4.3, 1));
    CHECK(s.lights[0].emissivity == dvec3(1, 1, 1));

    REQUIRE(s.materials.size() == 6);
    const char* const names[] = {"green", "red", "blue", "cyan", "yellow", "gray"};
    for (std::size_t i = 0; i < 6; ++i) CHECK(s.materials[i].name == names[i]);
    const auto& green = s.materials[0];
    CHECK(green.ambient == dvec3(0, 5, 0));
    CHECK(green.diffuse == dvec3(0));
    CHECK(green.specular == dvec3(0));
    CHECK(s.materials[1].ambient == dvec3(5, 0, 0));
    CHECK(s.materials[1].diffuse == dvec3(.7));
    CHECK(s.materials[1].specular == dvec3(.3));
    CHECK(s.materials[2].ambient == dvec3(0, 0, 5));
    CHECK(s.materials[2].diffuse == dvec3(.2));
    CHECK(s.materials[2].specular == dvec3(.8));
    const auto& cyan = s.materials[3];
    CHECK(cyan.ambient == dvec3(0, 4, 5));
    CHECK(cyan.diffuse == dvec3(.2));
    CHECK(cyan.specular == dvec3(.8));
    CHECK(cyan.alpha == 0.4);
    CHECK(cyan.ior == 1.000293);
    CHECK(cyan.transmissive());
    CHECK(s.materials[4].ambient == dvec3(5, 4, 0));
    CHECK(s.materials[5].ambient == dvec3(2, 2, 2));
    for (std::size_t i = 0; i < 6; ++i)
        if (i != 3) CHECK_FALSE(s.materials[i].transmissive());

    REQUIRE(s.objects.size() == 6);
    struct expected {
        const char* name;
        const char* kind;
        std::size_t material;
        int line;
    };
    const expected objects[] = {{"leftwall", "plane", 0, 43},     {"rightwall", "plane", 4, 49},
                                {"floor", "plane", 5, 59},        {"upperright", "sphere", 1, 65},
                                {"central", "sphere", 2, 71},     {"vitreous", "sphere", 3, 77}};
    for (std::size_t i = 0; i < 6; ++i) {
        INFO("object " << i);
        CHECK(s.objects[i].name == objects[i].name);
        CHECK(s.objects[i].kind == objects[i].kind);
        CHECK(s.objects[i].material == objects[i].material);
        CHECK(s.objects[i].where == photon::text_position{label, objects[i].line, 1});
    }
    CHECK(plane_of(s.objects[0]).normal == dvec3(3, 0, 1));
    CHECK(plane_of(s.objects[0]).point == dvec3(0, 0, 0));
    CHECK(plane_of(s.objects[1]).normal == dvec3(-3, 0, 1));
    CHECK(plane_of(s.objects[1]).point == dvec3(8, 0, 0));
    CHECK(plane_of(s.objects[2]).normal == dvec3(0, 1, 0));
    CHECK(plane_of(s.objects[2]).point == dvec3(0, -0.2, 0));
    CHECK(sphere_of(s.objects[3]).center == dvec3(6, 4, -2));
    CHECK(sphere_of(s.objects[3]).radius == 2.0);
    CHECK(sphere_of(s.objects[4]).center == dvec3(2, 2, -2));
    CHECK(sphere_of(s.objects[4]).radius == 1.3);
    CHECK(sphere_of(s.objects[5]).center == dvec3(4, 2, -1));
    CHECK(sphere_of(s.objects[5]).radius == 2.0);
}

namespace {

/// Every sphere lies wholly at z < 0 and its centre projects inside the picture.
void check_spheres_in_view(const photon::scene_description& s) {
    const photon::camera& c = s.cameras.at(0);
    for (const auto& d : s.objects) {
        if (d.kind != "sphere") continue;
        INFO("sphere " << d.name);
        const auto& g = sphere_of(d);
        CHECK(g.center.z + g.radius < 0.0);
        const auto p = c.project(g.center);
        REQUIRE(p.has_value());
        CHECK(p->column > 0.0);
        CHECK(p->column < c.width - 1.0);
        CHECK(p->row > 0.0);
        CHECK(p->row < c.height - 1.0);
    }
}

} // namespace

TEST_CASE("glass-over-floor: one light above a glass sphere over a gray floor", "[parser][scenes]") {
    const auto s = photon::read_scene_file(scene_path("glass-over-floor.txt"));
    REQUIRE(s.cameras.size() == 1);
    REQUIRE(s.lights.size() == 1);
    REQUIRE(s.objects.size() == 2);
    CHECK(s.objects[0].kind == "plane");
    CHECK(s.objects[1].kind == "sphere");
    const auto& glass = s.materials.at(s.objects[1].material);
    CHECK(glass.transmissive());
    CHECK(glass.ior == 1.5);
    CHECK_FALSE(s.materials.at(s.objects[0].material).transmissive());
    // The light is straight above the sphere, and the sphere above the floor.
    const auto& ball = sphere_of(s.objects[1]);
    CHECK(s.lights[0].location.x == ball.center.x);
    CHECK(s.lights[0].location.z == ball.center.z);
    CHECK(s.lights[0].location.y > ball.center.y + ball.radius);
    CHECK(ball.center.y - ball.radius > plane_of(s.objects[0]).point.y);
    check_spheres_in_view(s);
    // The focus under the sphere is in the picture too.
    CHECK(s.cameras[0].project(dvec3(ball.center.x, 0.0, ball.center.z)).has_value());
}

TEST_CASE("room: six walls, a glass and a mirror sphere, one light", "[parser][scenes]") {
    const auto s = photon::read_scene_file(scene_path("room.txt"));
    REQUIRE(s.lights.size() == 1);
    REQUIRE(s.objects.size() == 8);
    int planes = 0;
    int glass = 0;
    int mirror = 0;
    for (const auto& d : s.objects) {
        const auto& m = s.materials.at(d.material);
        if (d.kind == "plane") ++planes;
        if (d.kind == "sphere" && m.transmissive() && m.ior == 1.5) ++glass;
        if (d.kind == "sphere" && m.specular == dvec3(1)) ++mirror;
    }
    CHECK(planes == 6);
    CHECK(glass == 1);
    CHECK(mirror == 1);
    check_spheres_in_view(s);
    // Closed: the eye and the light are inside every wall (on the side its normal points to).
    for (const auto& d : s.objects) {
        if (d.kind != "plane") continue;
        INFO("wall " << d.name);
        const auto& g = plane_of(d);
        CHECK(glm::dot(g.normal, s.cameras.at(0).viewpoint - g.point) > 0.0);
        CHECK(glm::dot(g.normal, s.lights[0].location - g.point) > 0.0);
    }
}
