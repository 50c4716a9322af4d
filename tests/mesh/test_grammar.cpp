// The `mesh` block's grammar, which the mesh extension adds to the scene reader
// (photon/mesh/grammar.hpp, `mesh_scene_grammar`): every attribute, defaults, positions, path
// resolution and each rejection with its exact message, line and column; and the core reader,
// which does not know the block and says so at its position. (These cases were the core reader's
// tests while it knew `mesh`; messages and positions are the same.)
#include <photon/mesh/grammar.hpp>
#include <photon/scene/parser.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <variant>

using photon::dvec3;

namespace {

using photon::mesh_scene_grammar;

const photon::mesh_description& mesh_of(const photon::mesh_scene_grammar::object& d) {
    return std::get<photon::mesh_description>(d.geometry);
}

/// Reads `text` with the mesh-aware reader.
photon::mesh_scene_description read(const std::string& text, const std::string& file = "<string>",
                                    const std::filesystem::path& base_dir = {}) {
    return photon::parse_scene<mesh_scene_grammar>(text, file, {}, base_dir);
}

/// Reading `text` (labelled "t.txt") with the mesh-aware reader fails at line:column with exactly
/// `message`.
void check_error(const std::string& text, int line, int column, const std::string& message,
                 photon::parse_options options = {}) {
    INFO("scene text: " << text);
    try {
        (void)photon::parse_scene<mesh_scene_grammar>(text, "t.txt", options);
        FAIL("no parse_error");
    } catch (const photon::parse_error& e) {
        CHECK(e.file() == "t.txt");
        CHECK(e.line() == line);
        CHECK(e.column() == column);
        CHECK(e.message() == message);
        CHECK(std::string(e.what()) ==
              "t.txt:" + std::to_string(line) + ":" + std::to_string(column) + ": " + message);
    }
}

} // namespace

TEST_CASE("the mesh reader reads every kind, and every attribute of mesh", "[mesh][grammar]") {
    const auto s = read(R"(
camera cam { pixeldim 320 200 }
light lamp { location -1 2 -3 }
material m { ambient 1 2 3 }
sphere ball { material m center 1 -2 -3 radius 0.5 }
plane ground { material m normal 0 2 0 point 0 -1 0 }
mesh bunny { material m file bunny.off scale 2 translate 1 2 3 rotate 0 0 1 90 }
)");
    CHECK(s.cameras.size() == 1);
    CHECK(s.lights.size() == 1);
    CHECK(s.materials.size() == 1);
    REQUIRE(s.objects.size() == 3);
    CHECK(std::get<photon::sphere_description>(s.objects[0].geometry).radius == 0.5);
    CHECK(std::get<photon::plane_description>(s.objects[1].geometry).normal == dvec3(0, 2, 0));
    CHECK(s.objects[2].kind == "mesh");
    CHECK(s.objects[2].material == 0);
    const auto& g = mesh_of(s.objects[2]);
    CHECK(g.file == "bunny.off");
    CHECK(g.resolved_file == "bunny.off"); // no base folder given
    CHECK(g.scale == 2.0);
    CHECK(g.translate == dvec3(1, 2, 3));
    CHECK(g.rotate_axis == dvec3(0, 0, 1));
    CHECK(g.rotate_degrees == 90.0);
    CHECK(s.warnings.empty());
}

TEST_CASE("an unset mesh value takes its documented default", "[mesh][grammar]") {
    const auto s = read("material m { } mesh x { material m file a.off }");
    const auto& g = mesh_of(s.objects.at(0));
    CHECK(g.scale == 1.0);
    CHECK(g.translate == dvec3(0));
    CHECK(g.rotate_axis == dvec3(0, 1, 0));
    CHECK(g.rotate_degrees == 0.0);
}

TEST_CASE("a mesh block is positioned at its kind word, in file order", "[mesh][grammar]") {
    const auto s = read("  plane a { material m }\n"
                        "material m { }\n"
                        "\n"
                        "    sphere b\n{ material m }\n"
                        "mesh c { material m file c.off }\n",
                        "scene.txt");
    REQUIRE(s.objects.size() == 3);
    CHECK(s.objects[0].where == photon::text_position{"scene.txt", 1, 3});
    CHECK(s.objects[1].where == photon::text_position{"scene.txt", 4, 5});
    CHECK(s.objects[2].name == "c");
    CHECK(s.objects[2].where == photon::text_position{"scene.txt", 6, 1});
}

TEST_CASE("mesh paths resolve against the base folder unless absolute", "[mesh][grammar]") {
    const std::string text = "material m { }\n"
                             "mesh rel { material m file meshes/bunny.off }\n"
                             "mesh abs { material m file /data/cow.off scale 0.5 }\n";
    const auto s = read(text, "x.txt", "/scenes/here");
    REQUIRE(s.objects.size() == 2);
    CHECK(mesh_of(s.objects[0]).file == "meshes/bunny.off");
    CHECK(mesh_of(s.objects[0]).resolved_file ==
          (std::filesystem::path("/scenes/here") / "meshes/bunny.off").string());
    CHECK(mesh_of(s.objects[1]).file == "/data/cow.off");
    CHECK(mesh_of(s.objects[1]).resolved_file == "/data/cow.off");
    CHECK(mesh_of(s.objects[1]).scale == 0.5);
    CHECK(s.objects[0].where == photon::text_position{"x.txt", 2, 1});
}

TEST_CASE("read_scene_file<mesh_scene_grammar> resolves mesh paths against the file's folder",
          "[mesh][grammar]") {
    const auto dir = std::filesystem::temp_directory_path() / "photon-test-mesh-grammar";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const auto file = dir / "with-mesh.txt";
    std::ofstream(file) << "material m { }\nmesh cow { material m file cow.off }\n";
    const auto s = photon::read_scene_file<mesh_scene_grammar>(file);
    CHECK(s.file == file.string());
    CHECK(mesh_of(s.objects.at(0)).resolved_file == (dir / "cow.off").string());
    CHECK(s.objects.at(0).where == photon::text_position{file.string(), 2, 1});
    std::filesystem::remove_all(dir);
}

TEST_CASE("the core reader reports a mesh block as an unknown block kind", "[mesh][grammar]") {
    const std::string text = "material m { }\nsphere s { material m }\n"
                             "  mesh bunny { material m file bunny.off }\n";
    try {
        (void)photon::parse_scene(text, "meshy.txt");
        FAIL("no error");
    } catch (const photon::parse_error& e) {
        CHECK(std::string(e.what()) == "meshy.txt:3:3: unknown block kind 'mesh' (expected camera, "
                                       "light, material, plane or sphere)");
    }
    // Lenient, it skips the block with a warning; the mesh reader reads it.
    const auto skipped = photon::parse_scene(text, "meshy.txt", {.lenient = true});
    CHECK(skipped.objects.size() == 1);
    REQUIRE(skipped.warnings.size() == 1);
    CHECK(skipped.warnings[0] == "meshy.txt:3:3: skipped unknown block kind 'mesh' (block 'bunny')");
    CHECK(read(text, "meshy.txt").objects.size() == 2);
}

TEST_CASE("the mesh reader's messages list mesh among the kinds", "[mesh][grammar][errors]") {
    check_error("sphre b { }", 1, 1,
                "unknown block kind 'sphre' (expected camera, light, material, plane, sphere or mesh)");
    check_error("material m { } }", 1, 16,
                "expected a block kind (camera, light, material, plane, sphere or mesh), got '}'");
    // A kind word inside a block means its '}' was forgotten; `mesh` is one for this reader.
    check_error("material m { ambient 1 1 1\nmesh x { }", 2, 1,
                "expected '}' to close material 'm' (opened at t.txt:1:1), got 'mesh'");
}

TEST_CASE("mesh blocks are checked", "[mesh][grammar][errors]") {
    check_error("mesh x { size 3 }", 1, 10,
                "unknown attribute 'size' in mesh 'x' (expected material, file, scale, translate, "
                "rotate or '}')");
    check_error("mesh x { rotate 0 1 0 }", 1, 23, "expected 4 numbers after 'rotate', got '}'");
    check_error("material m { } mesh x { material m file a.off } sphere x { material m }", 1, 56,
                "duplicate name 'x': mesh 'x' is already defined at t.txt:1:16");
    check_error("mesh x { file a.off }", 1, 1,
                "expected 'material NAME' in mesh 'x' (every object needs a material)");
    check_error("material m { }\nmesh bunny { material m scale 2 }", 2, 1,
                "expected 'file PATH' in mesh 'bunny'");
    check_error("mesh x { material m file }", 1, 26, "expected a file path after 'file', got '}'");
    check_error("mesh x { file", 1, 14, "expected a file path after 'file', got end of file");
    check_error("mesh x { scale 0 }", 1, 16, "expected a number > 0 after 'scale', got '0'");
    check_error("mesh x { scale -2 }", 1, 16, "expected a number > 0 after 'scale', got '-2'");
    check_error("mesh x { rotate 0 0 0 45 }", 1, 10,
                "expected a non-zero rotation axis after 'rotate', got '0 0 0'");
    check_error("mesh x { rotate 0 1 0 quarter }", 1, 23,
                "expected 4 numbers after 'rotate', got 'quarter'");
    check_error("mesh x { translate 1 2 }", 1, 24, "expected 3 numbers after 'translate', got '}'");
}

TEST_CASE("mesh token soup is either read or rejected with a position inside the text",
          "[mesh][grammar][errors]") {
    // Fixed seed: the same soups every run.
    const std::uint32_t seed = 20240611;
    INFO("seed " << seed);
    std::mt19937 rng(seed);
    const char* const words[] = {"material", "sphere", "mesh", "{", "}", "m", "x", "file", "a.off",
                                 "rotate", "scale", "translate", "1", "-2", "0", "nan", "#", "\n"};
    const auto count = static_cast<int>(std::size(words));
    std::uniform_int_distribution<int> pick(0, count - 1);
    std::uniform_int_distribution<int> length(0, 40);
    int accepted = 0;
    for (int round = 0; round < 2000; ++round) {
        std::string text;
        for (int n = length(rng); n > 0; --n) (text += words[pick(rng)]) += ' ';
        const bool lenient_round = round % 2 == 1;
        INFO("text: " << text << " lenient " << lenient_round);
        try {
            (void)photon::parse_scene<mesh_scene_grammar>(text, "t.txt", {lenient_round});
            ++accepted;
        } catch (const photon::parse_error& e) {
            REQUIRE(e.line() >= 1);
            REQUIRE(e.column() >= 1);
            REQUIRE(std::string(e.what()).rfind("t.txt:", 0) == 0);
        }
    }
    CHECK(accepted > 0); // the empty soup, at least
}
