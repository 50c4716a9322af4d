// The photon-check executable: exit 0 on pass, 1 on fail, 2 on bad input with FILE:LINE:COLUMN;
// options refused before any work; --json output read back by a strict JSON reader.
#include "json_reader.hpp"
#include "judge.hpp"

#include <photon/io/photon_file.hpp>

#include <catch2/catch.hpp>

#include <cmath>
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

TEST_CASE("photon-check refuses bad options before any work, with exit 2", "[check][cli]") {
    const fs::path dir = fs::temp_directory_path() / ("photon-check-options-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string scene = std::string(PHOTON_SCENES_DIR) + "/airball.txt";
    std::ofstream(dir / "caustic.txt") << "4 -0.2 -1\n";
    std::ofstream(dir / "global.txt") << "1 -0.2 1\n";
    const std::string both = " --caustic " + (dir / "caustic.txt").string() + " --global " + (dir / "global.txt").string();
    struct bad {
        std::string arguments, says;
    };
    const bad cases[] = {
        {scene + both + " --seed -1", "--seed"},           // would wrap to 2^64 - 1 unchecked
        {scene + both + " --seed 1.5", "--seed"},
        {scene + both + " --reference 0", "--reference"},
        {scene + both + " --alpha 0.7", "--alpha"},
        {scene + both + " --alpha 0", "--alpha"},
        {scene + both + " --max-bounce -1", "--max-bounce"},
        {scene + both + " --json --quiet", "--json"},
        {(dir / "missing-scene.txt").string() + both, "missing-scene.txt"},
        {scene + " --caustic " + (dir / "none.txt").string() + " --global " + (dir / "global.txt").string(), "none.txt"},
        {scene + both + " --no-such-option", "--no-such-option"},
    };
    for (const bad& c : cases) {
        const auto r = run(dir, c.arguments);
        INFO("photon-check " << c.arguments << "\nstdout: " << r.out << "\nstderr: " << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.find(c.says) != std::string::npos);
        CHECK(r.out.find("reference:") == std::string::npos); // no reference run, no report
    }
    fs::remove_all(dir);
}

TEST_CASE("photon-check --json prints one JSON object with the result", "[check][cli][json]") {
    const fs::path dir = fs::temp_directory_path() / ("photon-check-json-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string scene = std::string(PHOTON_SCENES_DIR) + "/airball.txt";
    const std::string both = " --caustic " + (dir / "caustic.txt").string() + " --global " + (dir / "global.txt").string();
    const auto judge_json = [&](const test::photon_files& files) {
        write(dir / "caustic.txt", files.caustic);
        write(dir / "global.txt", files.global);
        return run(dir, scene + both + " --json");
    };

    SECTION("a pass") {
        const auto r = judge_json(test::library_run<photon::spec_bundle>(test::airball_scene(), 20'000, 3));
        INFO(r.out << r.err);
        CHECK(r.status == 0);
        const test::json j = test::parse_json(r.out);
        CHECK(j["pass"].boolean());
        CHECK(j["seed"].number() == 1.0);
        CHECK(j["alpha"].number() == 0.001);
        CHECK(j["caustic"]["photons"].number() == 20'000.0);
        CHECK(j["global"]["off_surface"].number() == 0.0);
        CHECK(j["global"]["per_surface"]["floor"]["file"].number() > 0.0);
        REQUIRE(j["tests"].items().size() == 7);
        for (const auto& t : j["tests"].items()) {
            CHECK_FALSE(t["rejected"].boolean());
            CHECK(t["p"].number() >= j["per_test_level"].number());
        }
        CHECK(j["features"].items().size() >= 7);
        CHECK(j["causes"].items().empty());
        CHECK(j["reasons"].items().empty());
    }
    SECTION("a fail with its causes, and photons off every surface") {
        auto files = test::mistaken_run({.snell_refraction = true, .downward_emission = true}, 20'000, 4);
        // The first global photon on the floor (y = -0.2) lifted off it.
        std::size_t lifted = 0;
        while (std::fabs(files.global[lifted].y + 0.2) > 1e-9) ++lifted;
        files.global[lifted].y += 1e-3;
        const auto r = judge_json(files);
        INFO(r.out << r.err);
        CHECK(r.status == 1);
        const test::json j = test::parse_json(r.out);
        CHECK_FALSE(j["pass"].boolean());
        CHECK(j["global"]["off_surface"].number() == 1.0);
        REQUIRE(j["global"]["first_off_surface"].items().size() == 1);
        CHECK(j["global"]["first_off_surface"].items()[0]["line"].number() == double(lifted + 1));
        CHECK(j["global"]["first_off_surface"].items()[0]["position"].items().size() == 3);
        std::vector<std::string> causes;
        for (const auto& c : j["causes"].items()) causes.push_back(c["mistake"].string());
        CHECK(causes == std::vector<std::string>{"downward_emission", "snell_refraction"});
        CHECK(j["simulated"].items().size() == 1);
        CHECK(j.has("features_given_simulated"));
        CHECK_FALSE(j["reasons"].items().empty());
    }
    fs::remove_all(dir);
}

TEST_CASE("the JSON reader the tests use is strict", "[check][json]") {
    const test::json j = test::parse_json(R"({"a": [1, -2.5e3, true, null], "b": "x\"y\u0041"})");
    CHECK(j["a"].items()[1].number() == -2500.0);
    CHECK(j["a"].items()[3].is_null());
    CHECK(j["b"].string() == "x\"yA");
    for (const char* bad : {"{", "[1,]", "{\"a\" 1}", "01", "1.", "nan", "\"tab\there\"", "{} {}", "inf"})
        CHECK_THROWS(test::parse_json(bad));
}
