// The photon-check executable: exit 0 on pass, 1 on fail, 2 on bad input with FILE:LINE:COLUMN.
#include "support.hpp"

#include <photon/io/photon_file.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
namespace test = photon::test;

namespace {

struct run_result {
    int status = -1;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

run_result run(const fs::path& dir, const std::string& arguments) {
    const std::string command = std::string(PHOTON_CHECK_EXE) + " " + arguments + " > " + (dir / "out").string() +
                                " 2> " + (dir / "err").string();
    const int raw = std::system(command.c_str());
    run_result r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(dir / "out");
    r.err = slurp(dir / "err");
    return r;
}

void write(const fs::path& p, const std::vector<photon::dvec3>& points) {
    std::ofstream out(p);
    struct at { photon::dvec3 x; photon::dvec3 position() const { return x; } };
    std::vector<at> v;
    for (const auto& x : points) v.push_back({x});
    photon::write_positions(out, v);
}

} // namespace

TEST_CASE("photon-check exits 0 on pass, 1 on fail, 2 on bad input", "[check][cli]") {
    const fs::path dir = fs::temp_directory_path() / ("photon-check-test-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string scene = std::string(PHOTON_SCENES_DIR) + "/airball.txt";
    auto files = test::library_run<photon::spec_bundle>(test::airball_scene(), 20'000, 3);
    write(dir / "caustic.txt", files.caustic);
    write(dir / "global.txt", files.global);
    const std::string both = " --caustic " + (dir / "caustic.txt").string() + " --global " + (dir / "global.txt").string();

    SECTION("the spec output of another seed passes") {
        const auto r = run(dir, scene + both + " --seed 1");
        INFO(r.out << r.err);
        CHECK(r.status == 0);
        CHECK(r.out.find("\nPASS\n") != std::string::npos);
    }
    SECTION("photons lifted off the floor fail") {
        for (auto& x : files.global) x.y += 1e-3;
        write(dir / "global.txt", files.global);
        const auto r = run(dir, scene + both);
        INFO(r.out << r.err);
        CHECK(r.status == 1);
        CHECK(r.out.find("\nFAIL\n") != std::string::npos);
        CHECK(r.out.find("lie on no surface") != std::string::npos);
    }
    SECTION("a malformed line is named by file, line and column") {
        std::ofstream(dir / "global.txt") << "1 -0.2 3\n4 -0.2 6\n7 -0.2 x9\n";
        const auto r = run(dir, scene + both);
        INFO(r.out << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.find((dir / "global.txt").string() + ":3:8: ") != std::string::npos);
    }
    SECTION("a missing file, a bad scene and a missing argument are bad input") {
        CHECK(run(dir, scene + " --caustic " + (dir / "none.txt").string() + " --global " +
                           (dir / "global.txt").string()).status == 2);
        std::ofstream(dir / "bad-scene.txt") << "sphere s { material m radius -1 }\n";
        const auto r = run(dir, (dir / "bad-scene.txt").string() + both);
        CHECK(r.status == 2);
        CHECK(r.err.find("bad-scene.txt:1:") != std::string::npos);
        CHECK(run(dir, scene + " --caustic " + (dir / "caustic.txt").string()).status == 2);
    }
    fs::remove_all(dir);
}
