// The benchmark programs as a user runs them: every option checked before any work. A bad value
// exits 2 with the option named and prints nothing on stdout (no table started), --help exits 0.
#include "run_program.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

namespace fs = std::filesystem;
using photon::test::run;
using photon::test::slurp;

namespace {
fs::path scratch(const std::string& name) { return photon::test::scratch("photon-bench-arguments-" + name); }

struct refusal {
    const char* arguments;
    const char* message; ///< what stderr must contain
};

void check_refusals(const std::string& program, const fs::path& dir, std::initializer_list<refusal> cases) {
    for (const auto& c : cases) {
        INFO(program << " " << c.arguments);
        const auto r = run(program, c.arguments, dir);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Catch::Contains(c.message));
        CHECK(r.out.empty());
    }
}
} // namespace

TEST_CASE("photon-bench refuses bad options before any work", "[bench][arguments]") {
    const fs::path dir = scratch("photon-bench");
    fs::create_directories(dir);
    std::ofstream(dir / "file") << "x\n";
    const std::string tmp_under_file = (dir / "file" / "tmp").string();
    const std::string cannot_make = "--tmp: cannot make '" + tmp_under_file + "'";
    check_refusals(PHOTON_BENCH, dir,
                   {{"--repeats 0", "--repeats: expected a whole number from 1 to 1000, got '0'"},
                    {"--repeats -1", "--repeats: expected a whole number from 1 to 1000, got '-1'"},
                    {"--repeats five", "--repeats: expected a whole number from 1 to 1000, got 'five'"},
                    {"--photons -5", "--photons: expected a whole number from 1 to 100000000, got '-5'"},
                    {"--photons 2.5e5", "--photons: expected a whole number from 1 to 100000000, got '2.5e5'"},
                    {"--photons 100000001", "--photons: expected a whole number from 1 to 100000000"},
                    {"--photons", "--photons: needs a value"},
                    {"--scene /nonexistent/scene.txt", "/nonexistent/scene.txt: cannot open scene file"},
                    {"--tmp ''", "--tmp: expected a folder name"},
                    {"--threads 2", "unknown option '--threads'"}});
    const auto r = run(PHOTON_BENCH, "--tmp " + tmp_under_file, dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(cannot_make));
    CHECK(slurp(dir / "file") == "x\n");
    CHECK(run(PHOTON_BENCH, "--help", dir).status == 0);
    fs::remove_all(dir);
}

TEST_CASE("photon-bench runs every table with small valid options", "[bench][arguments]") {
    const fs::path dir = scratch("photon-bench-ok");
    const auto r = run(PHOTON_BENCH, "--photons 300 --repeats 1 --tmp " + (dir / "tmp").string(), dir);
    REQUIRE(r.status == 0);
    for (const char* table : {"1. shoot()", "2. closest hit", "3. the spec run", "4. photon files"})
        CHECK_THAT(r.out, Catch::Contains(table));
    CHECK_THAT(r.out, Catch::Contains("same bytes"));
    CHECK_THAT(r.out, Catch::Contains("round trip exact"));
    fs::remove_all(dir);
}

TEST_CASE("photon-accuracy refuses bad options before any work", "[bench][arguments]") {
    const fs::path dir = scratch("photon-accuracy");
    fs::create_directories(dir);
    std::ofstream(dir / "file") << "x\n";
    check_refusals(PHOTON_ACCURACY, dir,
                   {{"--reference 5", "--reference: expected a whole number from 10000 to 100000000, got '5'"},
                    {"--reference -1", "--reference: expected a whole number from 10000 to 100000000, got '-1'"},
                    {"--reference 1e7", "--reference: expected a whole number from 10000 to 100000000, got '1e7'"},
                    {"--reference", "--reference: needs a value"},
                    {"--out", "--out: needs a value"},
                    {"--quick --fast", "unknown option '--fast'"}});
    const std::string under_file = (dir / "file" / "results").string();
    const auto r = run(PHOTON_ACCURACY, "--quick --out " + under_file, dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("--out: cannot make '" + under_file + "'"));
    CHECK(run(PHOTON_ACCURACY, "--help", dir).status == 0);
    fs::remove_all(dir);
}

TEST_CASE("render-bench and sppm-bench refuse bad options before any work", "[bench][arguments]") {
    const fs::path dir = scratch("render-sppm");
    fs::create_directories(dir);
    check_refusals(PHOTON_RENDER_BENCH, dir,
                   {{"--threads -1", "--threads: expected a whole number from 1 to 4096, got '-1'"},
                    {"--width 1", "--width: expected a whole number from 2 to 100000, got '1'"},
                    {"--reference 1e6", "--reference: expected a whole number"},
                    {"--width", "--width: needs a value"},
                    {"--sideways", "unknown option '--sideways'"}});
    check_refusals(PHOTON_SPPM_BENCH, dir,
                   {{"--seeds x", "--seeds: expected a whole number from 3 to 1000, got 'x'"}, // 3: the jackknife
                    {"--photons 0", "--photons: expected a whole number from 1 to 100000000, got '0'"},
                    {"--reference", "--reference: needs a value"},
                    {"--bogus", "unknown option '--bogus'"}});
    fs::remove_all(dir);
}

TEST_CASE("sppm-threads-bench refuses bad options and runs small", "[bench][arguments]") {
    const fs::path dir = scratch("sppm-threads");
    fs::create_directories(dir);
    check_refusals(PHOTON_SPPM_THREADS_BENCH, dir,
                   {{"--width 1", "--width: expected a whole number from 2 to 16384, got '1'"},
                    {"--repeats 0", "--repeats: expected a whole number from 1 to 1000, got '0'"},
                    {"--photons x", "--photons: expected a whole number from 1 to 1000000000, got 'x'"},
                    {"--iterations", "--iterations: needs a value"},
                    {"--bogus", "unknown option '--bogus'"}});
    CHECK(run(PHOTON_SPPM_THREADS_BENCH, "--scene " + (dir / "missing.txt").string(), dir).status == 2);
    // 1 and 2 threads on a tiny film: the images must agree (exit 0 says so too).
    const auto r = run(PHOTON_SPPM_THREADS_BENCH, "--width 16 --height 12 --iterations 2 --photons 3000 --repeats 1", dir);
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("same bits: yes"));
    CHECK_THAT(r.out, Catch::Contains("merge"));
    fs::remove_all(dir);
}
