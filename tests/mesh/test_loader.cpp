// `mesh` blocks through make_scene: placement, errors at the block's position, warnings.
#include "support.hpp"

#include <photon/scene/build.hpp>

#include <fstream>
#include <unistd.h>

using namespace photon;

namespace {

using mesh_scene = scene<sphere, plane, mesh>;

// A description with one glass material and one mesh block at scene.txt:7:1.
mesh_scene_description one_mesh(const mesh_description& g) {
    mesh_scene_description d;
    d.file = "scene.txt";
    material glass;
    glass.name = "glass";
    glass.alpha = 0.5;
    glass.ior = 1.5;
    d.materials.push_back(glass);
    mesh_scene_grammar::object o;
    o.name = "gem";
    o.kind = "mesh";
    o.where = {"scene.txt", 7, 1};
    o.geometry = g;
    d.objects.push_back(o);
    return d;
}

// An octahedron with vertices at +-1 on each axis, faces counter-clockwise from outside.
const std::string octahedron = "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
                               "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n"
                               "3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";

} // namespace

TEST_CASE("a mesh block is read, scaled, rotated and translated, in that order",
          "[mesh][loader]") {
    const test::scratch_dir s("photon-test-loader-");
    mesh_description g;
    g.file = "octahedron.off";
    g.resolved_file = s.write("octahedron.off", octahedron).string();
    g.scale = 2.0;
    g.rotate_axis = {0.0, 0.0, 3.0}; // any length
    g.rotate_degrees = 90.0;         // about z: +x goes to +y
    g.translate = {10.0, 0.0, 0.0};
    const auto sc = make_scene<mesh_scene>(one_mesh(g));
    const auto meshes = sc.objects<mesh>();
    REQUIRE(meshes.size() == 1);
    CHECK(meshes[0].size() == 8);
    CHECK(meshes[0].report().closed);
    CHECK_FALSE(meshes[0].report().flipped);
    CHECK(mesh_warnings(sc).empty());
    // The vertex (1, 0, 0) is now at (10, 2, 0): a ray down the y axis at x = 10 meets it at y = 2.
    const auto h = sc.closest_hit(ray_t({10.0, 5.0, 0.0}, {0.0, -1.0, 0.0}));
    REQUIRE(h);
    CHECK(h->t == Approx(3.0));
    CHECK(h->point.y == Approx(2.0));
    CHECK(h->normal.y > 0.0);
    CHECK(sc.material_at(*h).transmissive());
    CHECK(sc.surfaces()[h->surface].kind == "mesh");
    CHECK(sc.surfaces()[h->surface].name == "gem");
}

TEST_CASE("a negative scale mirrors the mesh and keeps its faces facing out", "[mesh][loader]") {
    const test::scratch_dir s("photon-test-loader-");
    mesh_description g;
    g.resolved_file = s.write("octahedron.off", octahedron).string();
    g.scale = -1.0;
    const auto sc = make_scene<mesh_scene>(one_mesh(g));
    const auto h = sc.closest_hit(ray_t({0.0, 0.0, 5.0}, {0.0, 0.0, -1.0}));
    REQUIRE(h);
    CHECK(h->normal.z > 0.0);
    CHECK(mesh_warnings(sc).empty()); // fixed by the placement, not flipped as inside out
}

TEST_CASE("mesh block errors are parse errors at the block", "[mesh][loader]") {
    const test::scratch_dir s("photon-test-loader-");
    const auto error_of = [](const mesh_description& g) -> std::string {
        try {
            (void)make_scene<mesh_scene>(one_mesh(g));
        } catch (const parse_error& e) {
            CHECK(e.file() == "scene.txt");
            CHECK(e.line() == 7);
            CHECK(e.column() == 1);
            return e.what();
        }
        return "no error";
    };
    mesh_description g;
    g.resolved_file = (s.dir / "nope.off").string();
    CHECK(error_of(g) == "scene.txt:7:1: mesh 'gem': cannot open mesh file '" +
                             g.resolved_file + "': no such file");
    g.resolved_file = s.write("broken.obj", "").string();
    CHECK(error_of(g) == "scene.txt:7:1: mesh 'gem': mesh file '" + g.resolved_file +
                             "' has no faces");
    g.resolved_file = s.write("empty.off", "OFF\n0 0 0\n").string();
    CHECK(error_of(g) == "scene.txt:7:1: mesh 'gem': mesh file '" + g.resolved_file +
                             "' has no faces");
    g.resolved_file = s.write("flat.off", "OFF\n3 2 0\n0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n3 0 0 1\n")
                          .string();
    CHECK(error_of(g) == "scene.txt:7:1: mesh 'gem': every face of '" + g.resolved_file +
                             "' is degenerate (2 skipped)");
    g.resolved_file = s.write("bad.ply", "ply\nformat nonsense\n").string();
    CHECK(error_of(g) == "scene.txt:7:1: mesh 'gem': " + g.resolved_file +
                             ":2:8: expected ascii, binary_little_endian or binary_big_endian, "
                             "found 'nonsense'");
    // The two files of issue 13: a header claiming 10^12 vertices (was std::bad_alloc) and a
    // `nan` coordinate (was "1 faces name vertices the file does not have").
    g.resolved_file = s.write("huge.off", "OFF\n1000000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n"
                                          "3 0 1 2\n").string();
    CHECK(error_of(g) == "scene.txt:7:1: mesh 'gem': " + g.resolved_file +
                             ":2:1: the header announces 1000000000000 vertices and 1 face, more "
                             "than the 27 bytes after it can hold");
    g.resolved_file = s.write("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n").string();
    CHECK(error_of(g) == "scene.txt:7:1: mesh 'gem': " + g.resolved_file +
                             ":4:3: the coordinate 'nan' is not finite");
    g.resolved_file = s.write("octahedron.off", octahedron).string();
    g.rotate_axis = dvec3(0.0);
    g.rotate_degrees = 30.0;
    CHECK(error_of(g) == "scene.txt:7:1: mesh 'gem': the rotation axis is zero");
    // Without `mesh` in the scene type, the block is refused by make_scene itself.
    g.rotate_degrees = 0.0;
    using plain_scene = scene<sphere, plane>;
    CHECK_THROWS_WITH(make_scene<plain_scene>(one_mesh(g)),
                      "scene.txt:7:1: this program's scene type has no 'mesh' primitive for "
                      "object 'gem'");
}

TEST_CASE("degenerate faces are skipped and counted in a warning at the block",
          "[mesh][loader]") {
    const test::scratch_dir s("photon-test-loader-");
    // The octahedron plus a face repeating a vertex (dropped by the reader) and a zero-area face
    // on three collinear new vertices (dropped by the mesh build).
    std::string text = octahedron;
    text.replace(text.find("6 8 0"), 5, "9 10 0");
    text.insert(text.find("3 0 2 4"), "2 2 2\n3 3 3\n4 4 4\n");
    text += "3 0 0 1\n3 6 7 8\n";
    mesh_description g;
    g.resolved_file = s.write("dirty.off", text).string();
    const auto sc = make_scene<mesh_scene>(one_mesh(g));
    const auto warnings = mesh_warnings(sc);
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0] == "scene.txt:7:1: warning: mesh 'gem': skipped 2 degenerate faces of '" +
                             g.resolved_file + "'");
    CHECK(sc.objects<mesh>()[0].size() == 8);
}

TEST_CASE("an inside-out closed mesh is reversed, with a warning", "[mesh][loader]") {
    const test::scratch_dir s("photon-test-loader-");
    std::string text = octahedron;
    // Reverse every face: "3 a b c" becomes "3 a c b".
    std::string out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("3 ", 0) == 0) {
            std::istringstream f(line);
            int n, a, b, c;
            f >> n >> a >> b >> c;
            line = "3 " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(b);
        }
        out += line + "\n";
    }
    mesh_description g;
    g.resolved_file = s.write("inside-out.off", out).string();
    const auto sc = make_scene<mesh_scene>(one_mesh(g));
    REQUIRE(mesh_warnings(sc).size() == 1);
    CHECK(mesh_warnings(sc)[0] == "scene.txt:7:1: warning: mesh 'gem': '" + g.resolved_file +
                                      "' is closed but inside out; its faces were reversed");
    const auto h = sc.closest_hit(ray_t({0.0, 0.0, 5.0}, {0.0, 0.0, -1.0}));
    REQUIRE(h);
    CHECK(h->normal.z > 0.0);
}
