// photon-shoot as a user runs it: the files it writes, its exit status on bad input, and that a
// failed run leaves nothing behind.
#include "run_program.hpp"

#include <photon/io/photon_file.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using photon::test::run_result;
using photon::test::slurp;

namespace {
run_result shoot(const std::string& arguments, const fs::path& dir) {
    return photon::test::run(PHOTON_SHOOT, arguments, dir);
}

fs::path scratch(const std::string& name) { return photon::test::scratch("photon-shoot-test-" + name); }
} // namespace

TEST_CASE("photon-shoot writes the six files and reports each pass", "[photon-shoot]") {
    const fs::path dir = scratch("ok");
    const auto r = shoot(std::string(PHOTON_SCENES_DIR) + "/airball.txt --caustic 3000 --global 2000 --out " +
                             (dir / "out").string(), dir);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("caustic  3000 stored of 3000 requested"));
    CHECK_THAT(r.out, Catch::Contains("global   2000 stored of 2000 requested"));
    CHECK_THAT(r.out, Catch::Contains("opaque first hit"));
    CHECK(photon::read_positions(dir / "out" / "caustic.txt").size() == 3000);
    CHECK(photon::read_positions(dir / "out" / "global.txt").size() == 2000);
    CHECK(photon::read_positions(dir / "out" / "photons.txt").size() == 5000);
    for (const char* png : {"caustic.png", "global.png", "photons.png"}) {
        const std::string bytes = slurp(dir / "out" / png);
        REQUIRE(bytes.size() > 8);
        CHECK(bytes.substr(1, 3) == "PNG");
    }
    for (const auto& entry : fs::directory_iterator(dir / "out"))
        CHECK(entry.path().extension() != ".partial");
    fs::remove_all(dir);
}

TEST_CASE("photon-shoot: a bad scene exits 2 with its position and writes nothing", "[photon-shoot]") {
    const fs::path dir = scratch("bad-scene");
    fs::create_directories(dir);
    std::ofstream(dir / "bad.txt") << "light l { location 0 1 0 }\nsphere s {\n  material m radius x\n}\n";
    const auto r = shoot((dir / "bad.txt").string() + " --out " + (dir / "out").string(), dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("bad.txt:3:21: expected a number after 'radius', got 'x'"));
    CHECK_FALSE(fs::exists(dir / "out"));
    fs::remove_all(dir);
}

TEST_CASE("photon-shoot: bad arguments exit 2 and write nothing", "[photon-shoot]") {
    const fs::path dir = scratch("bad-args");
    const std::string scene = std::string(PHOTON_SCENES_DIR) + "/airball.txt";
    const std::string out = " --out " + (dir / "out").string();
    CHECK(shoot(scene + " --policy nonsense" + out, dir).status == 2);
    CHECK(shoot(scene + " --caustic -3" + out, dir).status == 2);
    CHECK(shoot(scene + " --max-bounce x" + out, dir).status == 2);
    CHECK(shoot("--caustic 10" + out, dir).status == 2); // no scene
    CHECK(shoot((dir / "missing.txt").string() + out, dir).status == 2);
    CHECK_FALSE(fs::exists(dir / "out"));
    CHECK(shoot("--help", dir).status == 0);
    fs::remove_all(dir);
}

TEST_CASE("photon-shoot: a failure while writing exits 1 and leaves no file", "[photon-shoot]") {
    const fs::path dir = scratch("write-fails");
    fs::create_directories(dir / "out" / "photons.txt"); // a folder where a file must go
    const auto r = shoot(std::string(PHOTON_SCENES_DIR) + "/airball.txt --caustic 100 --global 100 --out " +
                             (dir / "out").string(), dir);
    CHECK(r.status == 1);
    CHECK_FALSE(fs::exists(dir / "out" / "caustic.txt"));
    CHECK_FALSE(fs::exists(dir / "out" / "global.txt"));
    for (const auto& entry : fs::directory_iterator(dir / "out"))
        CHECK(entry.path().filename() == "photons.txt"); // only the folder we put there
    fs::remove_all(dir);
}

TEST_CASE("photon-shoot: a scene with no light exits 2", "[photon-shoot]") {
    const fs::path dir = scratch("no-light");
    fs::create_directories(dir);
    std::ofstream(dir / "dark.txt") << "material m { diffuse 1 1 1 }\nplane p { material m }\n";
    const auto r = shoot((dir / "dark.txt").string() + " --out " + (dir / "out").string(), dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("no light"));
    CHECK_FALSE(fs::exists(dir / "out"));
    fs::remove_all(dir);
}

TEST_CASE("photon-shoot: negative, fractional, hex, overflowing and empty counts exit 2 before tracing",
          "[photon-shoot][arguments]") {
    // CLI11 alone wraps -1 into an unsigned (seed 18446744073709551615), reads 0x10 as 16,
    // saturates what overflows and takes '' as 0; each of these is refused with the option named.
    const fs::path dir = scratch("bad-numbers");
    const std::string scene = std::string(PHOTON_SCENES_DIR) + "/airball.txt";
    const std::string out = " --out " + (dir / "out").string();
    const struct {
        const char* option;
        const char* value;
        const char* range;
    } cases[] = {
        {"--seed", "-1", "0 to 18446744073709551615"},
        {"--seed", "18446744073709551616", "0 to 18446744073709551615"},
        {"--seed", "0x10", "0 to 18446744073709551615"},
        {"--seed", "''", "0 to 18446744073709551615"},
        {"--seed", "1.5", "0 to 18446744073709551615"},
        {"--caustic", "-1", "0 to 1000000000"},
        {"--caustic", "1e3", "0 to 1000000000"},
        {"--caustic", "1000000001", "0 to 1000000000"},
        {"--global", "ten", "0 to 1000000000"},
        {"--threads", "-1", "0 to 4096"},
        {"--threads", "4097", "0 to 4096"},
        {"--max-bounce", "-1", "0 to 1000"},
        {"--max-bounce", "2.5", "0 to 1000"},
    };
    for (const auto& c : cases) {
        const auto r = shoot(scene + " " + c.option + " " + c.value + out, dir);
        INFO(c.option << " " << c.value);
        CHECK(r.status == 2);
        const std::string shown = std::string(c.value) == "''" ? "" : c.value;
        CHECK_THAT(r.err, Catch::Contains(std::string(c.option) + ": expected a whole number from " +
                                          c.range + ", got '" + shown + "'"));
        CHECK_THAT(r.out, !Catch::Contains("random streams")); // refused before any tracing
    }
    CHECK_FALSE(fs::exists(dir / "out"));
    fs::remove_all(dir);
}

TEST_CASE("photon-shoot: the largest seed is taken as given", "[photon-shoot][arguments]") {
    const fs::path dir = scratch("largest-seed");
    const auto r = shoot(std::string(PHOTON_SCENES_DIR) + "/airball.txt --seed 18446744073709551615 "
                         "--threads 1 --caustic 10 --global 10 --out " + (dir / "out").string(), dir);
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("srand(18446744073709551615)"));
    fs::remove_all(dir);
}

TEST_CASE("photon-shoot: an --out that cannot be made or written exits 2 before tracing",
          "[photon-shoot][arguments]") {
    const fs::path dir = scratch("bad-out");
    fs::create_directories(dir);
    std::ofstream(dir / "file") << "not a folder\n";
    const std::string scene = std::string(PHOTON_SCENES_DIR) + "/airball.txt --caustic 100 --global 100";
    const fs::path under_file = dir / "file" / "x"; // as --out /etc/passwd/x
    auto r = shoot(scene + " --out " + under_file.string(), dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("--out: cannot make '" + under_file.string() + "': '" +
                                      (dir / "file").string() + "' is not a folder"));
    CHECK_THAT(r.out, !Catch::Contains("random streams"));
    r = shoot(scene + " --out " + (dir / "file").string(), dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("--out: '" + (dir / "file").string() + "' is not a folder"));
    r = shoot(scene + " --out ''", dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("--out: expected a folder name"));
    CHECK(slurp(dir / "file") == "not a folder\n");
    // Nothing left behind: no probe file, no folder.
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        CHECK((name == "file" || name == "stdout" || name == "stderr"));
    }
    fs::remove_all(dir);
}

TEST_CASE("photon-shoot: a refused run leaves none of the folders --out would have made",
          "[photon-shoot][arguments]") {
    const fs::path dir = scratch("refused-nested");
    fs::create_directories(dir);
    std::ofstream(dir / "dark.txt") << "material m { diffuse 1 1 1 }\nplane p { material m }\n";
    const auto r = shoot((dir / "dark.txt").string() + " --out " + (dir / "a" / "b" / "c").string(), dir);
    CHECK(r.status == 2);
    CHECK_FALSE(fs::exists(dir / "a"));
    fs::remove_all(dir);
}

TEST_CASE("photon-shoot: unknown options and values exit 2 with the option named", "[photon-shoot][arguments]") {
    const fs::path dir = scratch("unknown");
    const std::string scene = std::string(PHOTON_SCENES_DIR) + "/airball.txt --out " + (dir / "out").string();
    auto r = shoot(scene + " --streams sideways", dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("--streams: sideways not in {auto,sequential,keyed}"));
    r = shoot(scene + " --policy jensn", dir); // a misspelt bundle name
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("--policy"));
    r = shoot(scene + " --photons 10", dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("--photons"));
    r = shoot(scene + " --seed", dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("--seed"));
    CHECK_FALSE(fs::exists(dir / "out"));
    fs::remove_all(dir);
}
