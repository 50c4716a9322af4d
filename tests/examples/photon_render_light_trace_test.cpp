// photon-render --method light-trace as a user runs it: the closed sphere's closed form read back
// from the PFM it writes, within the image mean's standard error that the program prints (z 3.29,
// two-sided 1e-3), the same bytes for 1 and 3 threads, and --photons 1 refused (exit 2, the option
// named, nothing written).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace fs = std::filesystem;

// Its own namespace: the test executable is one translation unit (a unity build) with the other
// sources, whose file-local helpers have the same names.
namespace light_trace_test {
namespace {
std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct run_result {
    int status;
    std::string out, err;
};

run_result run(const std::string& arguments, const fs::path& dir) {
    const std::string command = std::string(PHOTON_RENDER) + " " + arguments + " --no-progress >" +
                                (dir / "stdout").string() + " 2>" + (dir / "stderr").string();
    const int raw = std::system(command.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "stdout"), slurp(dir / "stderr")};
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("photon-render-lt-test-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// The mean of a colour PFM's red channel (the file's pixel order does not matter for a mean).
double pfm_red_mean(const fs::path& p, int& pixels) {
    const std::string bytes = slurp(p);
    std::istringstream head(bytes);
    std::string magic;
    int w = 0, h = 0;
    double scale = 0;
    head >> magic >> w >> h >> scale;
    pixels = w * h;
    const std::size_t start = std::size_t(head.tellg()) + 1;
    if (magic != "PF" || bytes.size() != start + std::size_t(12 * w * h)) return -1.0;
    double sum = 0;
    for (int i = 0; i < w * h; ++i) {
        float v;
        std::memcpy(&v, bytes.data() + start + std::size_t(12 * i), 4);
        sum += v;
    }
    return sum / (w * h);
}

const std::string scenes = PHOTON_SCENES_DIR;
} // namespace

TEST_CASE("photon-render --method light-trace: the closed sphere's L within the printed standard error",
          "[examples][render][light-trace]") {
    const fs::path dir = scratch("sphere");
    const std::string base = scenes + "/closed-sphere.txt --method light-trace --photons 200000 --width 16 --height 12";
    const run_result one = run(base + " --threads 1 --out " + (dir / "one.pfm").string(), dir);
    INFO(one.out << one.err);
    REQUIRE(one.status == 0);
    // "trace    200000 photons a light in ... s; image mean M +- S (1 SE); ..."
    const auto at = one.out.find("image mean ");
    REQUIRE(at != std::string::npos);
    std::istringstream line(one.out.substr(at + 11));
    double printed_mean = 0, se = 0;
    std::string plus_minus;
    line >> printed_mean >> plus_minus >> se;
    REQUIRE(se > 0.0);
    int pixels = 0;
    const double mean = pfm_red_mean(dir / "one.pfm", pixels);
    REQUIRE(pixels == 16 * 12);
    // R = 10, rho = 0.5, Phi = 1: L = rho Phi / (4 pi^2 R^2 (1 - rho)).
    const double expected = 0.5 / (4.0 * std::numbers::pi * std::numbers::pi * 100.0 * 0.5);
    INFO("seed 1 (the default); PFM mean " << mean << ", printed " << printed_mean << " +- " << se << ", L " << expected);
    CHECK(std::fabs(mean - expected) <= 3.29 * se);
    CHECK(std::fabs(mean - printed_mean) <= 1e-5 * expected); // printed to 6 digits, the PFM in float
    const run_result three = run(base + " --threads 3 --out " + (dir / "three.pfm").string(), dir);
    REQUIRE(three.status == 0);
    CHECK(slurp(dir / "one.pfm") == slurp(dir / "three.pfm"));
    CHECK(slurp(dir / "one.png") == slurp(dir / "three.png"));
}

TEST_CASE("photon-render --method light-trace: --photons 1 exits 2 and writes nothing", "[examples][render][light-trace]") {
    const fs::path dir = scratch("bad");
    const run_result r = run(scenes + "/closed-sphere.txt --method light-trace --photons 1 --out " +
                                 (dir / "x.pfm").string(), dir);
    CHECK(r.status == 2);
    CHECK(r.err.find("--photons") != std::string::npos);
    CHECK(!fs::exists(dir / "x.pfm"));
    CHECK(!fs::exists(dir / "x.png"));
}

} // namespace light_trace_test
