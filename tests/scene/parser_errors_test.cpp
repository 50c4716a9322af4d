// The scene reader on bad input: each rejection with its exact message, line and column; and the
// lenient mode, which skips unknown words with a warning and rejects everything else.
#include <photon/scene/parser.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <variant>

namespace {

/// The parse_error that reading `text` (labelled "t.txt") throws; fails the test if none is.
photon::parse_error error_of(const std::string& text, photon::parse_options options = {}) {
    try {
        (void)photon::parse_scene(text, "t.txt", options);
    } catch (const photon::parse_error& e) {
        return e;
    }
    FAIL("no parse_error for: " << text);
    throw std::logic_error("unreachable");
}

/// Reading `text` fails at line:column with exactly `message`.
void check_error(const std::string& text, int line, int column, const std::string& message,
                 photon::parse_options options = {}) {
    INFO("scene text: " << text);
    const photon::parse_error e = error_of(text, options);
    CHECK(e.file() == "t.txt");
    CHECK(e.line() == line);
    CHECK(e.column() == column);
    CHECK(e.message() == message);
    CHECK(std::string(e.what()) ==
          "t.txt:" + std::to_string(line) + ":" + std::to_string(column) + ": " + message);
}

const photon::parse_options lenient{true};

} // namespace

TEST_CASE("the message has the compiler form FILE:LINE:COLUMN: message", "[parser][errors]") {
    const std::string text = "material m { }\nsphere ball {\n  material m\n  radius abc\n}\n";
    try {
        (void)photon::parse_scene(text, "airball.txt");
        FAIL("no error");
    } catch (const photon::parse_error& e) {
        CHECK(std::string(e.what()) == "airball.txt:4:10: expected a number after 'radius', got 'abc'");
        CHECK(e.where() == photon::text_position{"airball.txt", 4, 10});
    }
}

TEST_CASE("unknown block kinds and stray braces are rejected", "[parser][errors]") {
    check_error("sphre b { }", 1, 1,
                "unknown block kind 'sphre' (expected camera, light, material, plane or sphere)");
    check_error("material m { }\n  lamp l { }", 2, 3,
                "unknown block kind 'lamp' (expected camera, light, material, plane or sphere)");
    check_error("material m { } }", 1, 16,
                "expected a block kind (camera, light, material, plane or sphere), got '}'");
    check_error("{ }", 1, 1,
                "expected a block kind (camera, light, material, plane or sphere), got '{'");
}

TEST_CASE("unknown attributes are rejected, naming the block and what it takes", "[parser][errors]") {
    check_error("material m { }\nsphere ball { material m radus 1 }", 2, 26,
                "unknown attribute 'radus' in sphere 'ball' (expected material, center, radius or '}')");
    check_error("plane p { center 0 0 0 }", 1, 11,
                "unknown attribute 'center' in plane 'p' (expected material, normal, point or '}')");
    check_error("camera c { eye 1 2 3 }", 1, 12,
                "unknown attribute 'eye' in camera 'c' (expected pixeldim, worlddim, viewpoint or '}')");
    check_error("light l { color 1 1 1 }", 1, 11,
                "unknown attribute 'color' in light 'l' (expected location, emissivity or '}')");
    check_error("material m { shininess 3 }", 1, 14,
                "unknown attribute 'shininess' in material 'm' (expected ambient, diffuse, specular, "
                "alpha, ior or '}')");
    check_error("sphere s { { } }", 1, 12, "expected an attribute of sphere 's' or '}', got '{'");
}

TEST_CASE("a missing '{' is reported at the token found instead", "[parser][errors]") {
    check_error("sphere ball material m }", 1, 13,
                "expected '{' after sphere 'ball', got 'material'");
    check_error("camera c\n", 2, 1, "expected '{' after camera 'c', got end of file");
    check_error("light l }", 1, 9, "expected '{' after light 'l', got '}'");
}

TEST_CASE("a missing '}' names the block and where it opened", "[parser][errors]") {
    // At the end of the text: the position just past its last character.
    check_error("material m { }\nsphere ball {\n  material m\n  radius 2\n", 5, 1,
                "expected '}' to close sphere 'ball' (opened at t.txt:2:1), got end of file");
    check_error("light l { location 1 2 3", 1, 25,
                "expected '}' to close light 'l' (opened at t.txt:1:1), got end of file");
    check_error("camera c { # no end", 1, 20,
                "expected '}' to close camera 'c' (opened at t.txt:1:1), got end of file");
    // A block kind where an attribute should be: the '}' was forgotten before the next block.
    check_error("material m { ambient 1 1 1\nsphere s { material m }", 2, 1,
                "expected '}' to close material 'm' (opened at t.txt:1:1), got 'sphere'");
    check_error("light l {\nmaterial m { }", 2, 1,
                "expected '}' to close light 'l' (opened at t.txt:1:1), got 'material'");
}

TEST_CASE("missing and non-numeric values quote the attribute and the token", "[parser][errors]") {
    check_error("sphere s { radius abc }", 1, 19, "expected a number after 'radius', got 'abc'");
    check_error("sphere s { radius }", 1, 19, "expected a number after 'radius', got '}'");
    check_error("sphere s { radius", 1, 18, "expected a number after 'radius', got end of file");
    check_error("sphere s { center 1 2 }", 1, 23, "expected 3 numbers after 'center', got '}'");
    check_error("light l { emissivity 1 x 1 }", 1, 24,
                "expected 3 numbers after 'emissivity', got 'x'");
    check_error("material m { alpha high }", 1, 20, "expected a number after 'alpha', got 'high'");
    check_error("camera c { worlddim 8 }", 1, 23, "expected 2 numbers after 'worlddim', got '}'");
    // Forms that are not numbers: the whole token must be one.
    const auto bad = GENERATE("+-2", "++2", "+", "-", "1e", "0x10", "1,5", "2abc", ".", "1..2", "e5");
    check_error(std::string("sphere s { radius ") + bad + " }", 1, 19,
                std::string("expected a number after 'radius', got '") + bad + "'");
}

TEST_CASE("NaN, infinity and out-of-range numbers are rejected", "[parser][errors]") {
    const auto bad = GENERATE("nan", "NaN", "+nan", "inf", "-inf", "infinity", "nan(1)");
    check_error(std::string("light l { location 0 ") + bad + " 0 }", 1, 22,
                std::string("expected a finite number after 'location', got '") + bad + "'");
    check_error("sphere s { radius 1e999 }", 1, 19,
                "expected a number within the range of double after 'radius', got '1e999'");
    check_error("sphere s { radius 1e-400 }", 1, 19,
                "expected a number within the range of double after 'radius', got '1e-400'");
}

TEST_CASE("a block needs a name", "[parser][errors]") {
    check_error("sphere { }", 1, 8, "expected a name after 'sphere', got '{'");
    check_error("material m { }\nmaterial", 2, 9,
                "expected a name after 'material', got end of file");
    check_error("light } ", 1, 7, "expected a name after 'light', got '}'");
}

TEST_CASE("duplicate names name the earlier definition", "[parser][errors]") {
    check_error("material red { }\nmaterial red { }", 2, 10,
                "duplicate name 'red': material 'red' is already defined at t.txt:1:1");
    // Objects share one namespace whatever their kind.
    check_error("material m { }\n  sphere x { material m }\nplane x { material m }", 3, 7,
                "duplicate name 'x': sphere 'x' is already defined at t.txt:2:3");
    check_error("light l { } light l { }", 1, 19,
                "duplicate name 'l': light 'l' is already defined at t.txt:1:1");
    check_error("camera c { } camera c { }", 1, 21,
                "duplicate name 'c': camera 'c' is already defined at t.txt:1:1");
}

TEST_CASE("object materials must exist and are required", "[parser][errors]") {
    check_error("material red { }\nsphere s {\n  material steel\n}", 3, 12,
                "unknown material 'steel' for sphere 's' (no material block has that name)");
    // Names resolve at the end, so the first unknown one in file order is reported.
    check_error("plane a { material x } sphere b { material y }", 1, 20,
                "unknown material 'x' for plane 'a' (no material block has that name)");
    check_error("sphere s { radius 1 }", 1, 1,
                "expected 'material NAME' in sphere 's' (every object needs a material)");
    check_error("\n  plane p { normal 0 0 1 }", 2, 3,
                "expected 'material NAME' in plane 'p' (every object needs a material)");
    check_error("sphere s { material }", 1, 21,
                "expected a material name after 'material', got '}'");
    check_error("sphere s { material", 1, 20,
                "expected a material name after 'material', got end of file");
}

TEST_CASE("geometry values are checked at their tokens", "[parser][errors]") {
    check_error("material m { } plane p { material m normal 0 0 0 }", 1, 37,
                "expected a non-zero normal after 'normal', got '0 0 0'");
    check_error("plane p { normal -0 0.0 +0 }", 1, 11,
                "expected a non-zero normal after 'normal', got '-0 0.0 +0'");
    check_error("plane p { normal 1e-200 0 0 }", 1, 11,
                "expected a normal whose squared length fits a double after 'normal', got '1e-200 0 0'");
    check_error("plane p { normal 1e200 1 0 }", 1, 11,
                "expected a normal whose squared length fits a double after 'normal', got '1e200 1 0'");
    check_error("sphere s { radius 0 }", 1, 19, "expected a number > 0 after 'radius', got '0'");
    check_error("sphere s { radius -1.5 }", 1, 19,
                "expected a number > 0 after 'radius', got '-1.5'");
}

TEST_CASE("camera values are checked at their tokens", "[parser][errors]") {
    // pixeldim: integers >= 2 (the image's W-1 and H-1 are divisors).
    check_error("camera c { pixeldim 0 480 }", 1, 21,
                "expected 2 integers >= 2 after 'pixeldim', got '0'");
    check_error("camera c { pixeldim 640 1 }", 1, 25,
                "expected 2 integers >= 2 after 'pixeldim', got '1'");
    check_error("camera c { pixeldim -3 4 }", 1, 21,
                "expected 2 integers >= 2 after 'pixeldim', got '-3'");
    check_error("camera c { pixeldim 2.5 4 }", 1, 21,
                "expected 2 integers >= 2 after 'pixeldim', got '2.5'");
    check_error("camera c { pixeldim 1e10 4 }", 1, 21,
                "expected 2 integers >= 2 after 'pixeldim', got '1e10'");
    check_error("camera c { pixeldim nan 4 }", 1, 21,
                "expected 2 integers >= 2 after 'pixeldim', got 'nan'");
    check_error("camera c { pixeldim wide 4 }", 1, 21,
                "expected 2 integers >= 2 after 'pixeldim', got 'wide'");
    check_error("camera c { pixeldim 640 }", 1, 25,
                "expected 2 integers >= 2 after 'pixeldim', got '}'");
    check_error("camera c { worlddim 8 0 }", 1, 23,
                "expected a number > 0 after 'worlddim', got '0'");
    check_error("camera c { worlddim -8 6 }", 1, 21,
                "expected a number > 0 after 'worlddim', got '-8'");
    check_error("camera c { viewpoint 4 3 }", 1, 26,
                "expected 3 numbers after 'viewpoint', got '}'");
    // The eye must look at the image plane z = 0 from z > 0; the error is at the z value.
    check_error("camera c { viewpoint 4 3 0 }", 1, 26,
                "expected a viewpoint in front of the image plane (z > 0) after 'viewpoint', got '4 3 0'");
    check_error("camera c {\n viewpoint 4 3 -6 }", 2, 16,
                "expected a viewpoint in front of the image plane (z > 0) after 'viewpoint', got '4 3 -6'");
}

TEST_CASE("a transmissive material needs an ior > 0", "[parser][errors]") {
    check_error("material glass {\n  alpha .4\n  ior 0\n}", 3, 7,
                "expected a number > 0 after 'ior', got '0' (material 'glass' is transmissive: "
                "alpha .4)");
    // The ior may come first: the check waits for the end of the block.
    check_error("material glass { ior -1.5 alpha 1 }", 1, 22,
                "expected a number > 0 after 'ior', got '-1.5' (material 'glass' is transmissive: "
                "alpha 1)");
}

TEST_CASE("read_scene_file reports a file it cannot open", "[parser][errors]") {
    const auto missing = std::filesystem::temp_directory_path() / "photon-no-such-dir" / "none.txt";
    try {
        (void)photon::read_scene_file(missing);
        FAIL("no error");
    } catch (const photon::parse_error& e) {
        CHECK(e.file() == missing.string());
        CHECK(e.line() == 0);
        CHECK(e.column() == 0);
        CHECK(e.message() == "cannot open scene file: No such file or directory");
        CHECK(std::string(e.what()) ==
              missing.string() + ": cannot open scene file: No such file or directory");
    }
    const auto dir = std::filesystem::temp_directory_path();
    try {
        (void)photon::read_scene_file(dir);
        FAIL("no error");
    } catch (const photon::parse_error& e) {
        CHECK(e.line() == 0);
        CHECK(std::string(e.what()) == dir.string() + ": cannot open scene file: it is a directory");
    }
}

TEST_CASE("read_scene_file labels positions with the path as given", "[parser][errors]") {
    const auto dir = std::filesystem::temp_directory_path() / "photon-test-scene-label";
    std::filesystem::create_directories(dir);
    const auto file = dir / "bad.txt";
    std::ofstream(file) << "sphere s {\n  radius abc\n}\n";
    try {
        (void)photon::read_scene_file(file);
        FAIL("no error");
    } catch (const photon::parse_error& e) {
        CHECK(std::string(e.what()) ==
              file.string() + ":2:10: expected a number after 'radius', got 'abc'");
    }
    std::filesystem::remove_all(dir);
}

// ---- lenient mode ---------------------------------------------------------------------------------

TEST_CASE("lenient mode skips an unknown attribute and the numbers after it", "[parser][lenient]") {
    const std::string text = "material m { shininess 3 .5 -1e2 diffuse 1 1 1 }\n"
                             "sphere ball { material m glow 2 radius 4 }\n"
                             "light l { hue red location 1 2 3 }\n";
    const auto s = photon::parse_scene(text, "t.txt", lenient);
    CHECK(s.materials.at(0).diffuse == photon::dvec3(1, 1, 1));
    CHECK(std::get<photon::sphere_description>(s.objects.at(0).geometry).radius == 4.0);
    CHECK(s.lights.at(0).location == photon::dvec3(1, 2, 3));
    // A word value is not skipped with its attribute: it is read as the next attribute.
    REQUIRE(s.warnings.size() == 4);
    CHECK(s.warnings[0] == "t.txt:1:14: skipped unknown attribute 'shininess' in material 'm'");
    CHECK(s.warnings[1] == "t.txt:2:26: skipped unknown attribute 'glow' in sphere 'ball'");
    CHECK(s.warnings[2] == "t.txt:3:11: skipped unknown attribute 'hue' in light 'l'");
    CHECK(s.warnings[3] == "t.txt:3:15: skipped unknown attribute 'red' in light 'l'");
    // The same text is an error in the default, strict mode.
    check_error(text, 1, 14,
                "unknown attribute 'shininess' in material 'm' (expected ambient, diffuse, specular, "
                "alpha, ior or '}')");
}

TEST_CASE("lenient mode skips unknown top-level words and whole unknown blocks", "[parser][lenient]") {
    const std::string text = "texture wood { color 1 2 3 grain { fine } }\n"
                             "options { verbose }\n"
                             "version 2\n"
                             "material m { }\n"
                             "sphere s { material m }\n";
    const auto s = photon::parse_scene(text, "t.txt", lenient);
    CHECK(s.materials.size() == 1);
    REQUIRE(s.objects.size() == 1);
    CHECK(s.objects[0].where == photon::text_position{"t.txt", 5, 1});
    REQUIRE(s.warnings.size() == 4);
    CHECK(s.warnings[0] == "t.txt:1:1: skipped unknown block kind 'texture' (block 'wood')");
    CHECK(s.warnings[1] == "t.txt:2:1: skipped unknown block kind 'options'");
    CHECK(s.warnings[2] == "t.txt:3:1: skipped unknown word 'version'");
    CHECK(s.warnings[3] == "t.txt:3:9: skipped unknown word '2'");
    check_error(text, 1, 1,
                "unknown block kind 'texture' (expected camera, light, material, plane or sphere)");
}

TEST_CASE("lenient mode still rejects everything but unknown words", "[parser][lenient]") {
    check_error("texture wood { color 1 {", 1, 25,
                "expected '}' to close texture 'wood' (opened at t.txt:1:1), got end of file", lenient);
    check_error("sphere s { material steel }", 1, 21,
                "unknown material 'steel' for sphere 's' (no material block has that name)", lenient);
    check_error("sphere s { radius abc }", 1, 19,
                "expected a number after 'radius', got 'abc'", lenient);
    check_error("material m { ambient 1 1 1\nsphere s { material m }", 2, 1,
                "expected '}' to close material 'm' (opened at t.txt:1:1), got 'sphere'", lenient);
    check_error("sphere s material m }", 1, 10,
                "expected '{' after sphere 's', got 'material'", lenient);
    check_error("material m { } }", 1, 16,
                "expected a block kind (camera, light, material, plane or sphere), got '}'", lenient);
    check_error("light l { glow 1", 1, 17,
                "expected '}' to close light 'l' (opened at t.txt:1:1), got end of file", lenient);
    check_error("sphere s { radius 0 }", 1, 19,
                "expected a number > 0 after 'radius', got '0'", lenient);
}

TEST_CASE("token soup is either read or rejected with a position inside the text", "[parser][errors]") {
    // Fixed seed: the same soups every run.
    const std::uint32_t seed = 20240611;
    INFO("seed " << seed);
    std::mt19937 rng(seed);
    const char* const words[] = {"camera", "light", "material", "sphere", "plane", "mesh", "{", "}",
                                 "m", "x", "radius", "center", "normal", "alpha", "ior", "file",
                                 "pixeldim", "worlddim", "rotate", "scale", "1", "-2", ".5", "0",
                                 "nan", "abc", "#", "\n", "foo", "2{", "}}"};
    const auto count = static_cast<int>(std::size(words));
    std::uniform_int_distribution<int> pick(0, count - 1);
    std::uniform_int_distribution<int> length(0, 40);
    int accepted = 0;
    for (int round = 0; round < 3000; ++round) {
        std::string text;
        for (int n = length(rng); n > 0; --n) (text += words[pick(rng)]) += ' ';
        const bool lenient_round = round % 2 == 1;
        INFO("text: " << text << " lenient " << lenient_round);
        try {
            (void)photon::parse_scene(text, "t.txt", photon::parse_options{lenient_round});
            ++accepted;
        } catch (const photon::parse_error& e) {
            REQUIRE(e.line() >= 1);
            REQUIRE(e.column() >= 1);
            REQUIRE(std::string(e.what()).rfind("t.txt:", 0) == 0);
        }
    }
    CHECK(accepted > 0); // the empty soup, at least
}
