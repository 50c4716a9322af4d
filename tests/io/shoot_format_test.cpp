// photon-shoot --format: txt is the spec's files as before, ply the PLY files, both each of them
// byte for byte; the output does not depend on the threads; a bad format is refused up front.
#include <photon/io/ply.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs photon-shoot on airball with `arguments`, writing into DIR/out; returns the exit status.
int shoot(const std::string& arguments, const fs::path& dir) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string command = std::string(PHOTON_SHOOT) + " " + PHOTON_SCENES_DIR +
                                "/airball.txt --seed 7 --caustic 3000 --global 2000 --no-progress --out " +
                                (dir / "out").string() + " " + arguments + " >" + (dir / "log").string() + " 2>&1";
    const int raw = std::system(command.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

fs::path scratch(const std::string& name) { return fs::temp_directory_path() / ("photon-format-test-" + name); }

} // namespace

TEST_CASE("photon-shoot --format txt, ply, both: each format's files byte for byte", "[photon-shoot][ply]") {
    const fs::path txt = scratch("txt"), ply = scratch("ply"), both = scratch("both"), ply1 = scratch("ply1");
    REQUIRE(shoot("--threads 2", txt) == 0); // the default format
    REQUIRE(shoot("--threads 2 --format ply", ply) == 0);
    REQUIRE(shoot("--threads 2 --format both", both) == 0);
    REQUIRE(shoot("--threads 1 --streams keyed --format ply", ply1) == 0);
    for (const char* kind : {"caustic", "global", "photons"}) {
        INFO(kind);
        const std::string name(kind);
        CHECK(fs::exists(txt / "out" / (name + ".txt")));
        CHECK_FALSE(fs::exists(txt / "out" / (name + ".ply")));
        CHECK_FALSE(fs::exists(ply / "out" / (name + ".txt")));
        CHECK(slurp(both / "out" / (name + ".txt")) == slurp(txt / "out" / (name + ".txt")));
        const std::string ply_bytes = slurp(ply / "out" / (name + ".ply"));
        CHECK(slurp(both / "out" / (name + ".ply")) == ply_bytes);
        CHECK(slurp(ply1 / "out" / (name + ".ply")) == ply_bytes); // keyed: same on 1 thread as on 2
        CHECK(slurp(ply / "out" / (name + ".png")) == slurp(txt / "out" / (name + ".png")));
        // The header: the record count the kind has, and the scene and seed in a comment.
        const std::size_t body = ply_bytes.find("end_header\n") + 11;
        const std::size_t count = name == "caustic" ? 3000 : name == "global" ? 2000 : 5000;
        CHECK(ply_bytes.size() - body == count * photon::ply_record_size);
        CHECK(ply_bytes.find("element vertex " + std::to_string(count) + "\n") < body);
        CHECK(ply_bytes.find("/airball.txt, seed 7, policy spec, keyed streams") < body);
    }
    for (const auto& dir : {txt, ply, both, ply1}) fs::remove_all(dir);
}

TEST_CASE("photon-shoot --format with another value exits 2 before writing anything", "[photon-shoot][ply]") {
    const fs::path dir = scratch("bad");
    CHECK(shoot("--format xml", dir) == 2);
    CHECK_FALSE(fs::exists(dir / "out"));
    CHECK_THAT(slurp(dir / "log"), Catch::Contains("--format"));
    fs::remove_all(dir);
}
