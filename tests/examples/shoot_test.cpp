// photon-shoot as a user runs it: the files it writes, its exit status on bad input, and that a
// failed run leaves nothing behind.
#include <photon/io/photon_file.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {
struct run_result {
    int status;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

run_result shoot(const std::string& arguments, const fs::path& dir) {
    fs::create_directories(dir);
    const std::string command = std::string(PHOTON_SHOOT) + " " + arguments + " >" +
                                (dir / "stdout").string() + " 2>" + (dir / "stderr").string();
    const int raw = std::system(command.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "stdout"), slurp(dir / "stderr")};
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("photon-shoot-test-" + name);
    fs::remove_all(dir);
    return dir;
}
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
