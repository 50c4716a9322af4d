// photon-render as a user runs it: the closed sphere's closed form read back from the PFM it
// writes, the EXR and PNG beside it, the same bytes for 1 and 3 threads, and exit status 2 with
// the option (or FILE:LINE:COLUMN) named and nothing written on bad input.
#include "../render/knn_bounds.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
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
namespace render_test {
namespace {
struct run_result {
    int status;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

run_result run(const std::string& arguments, const fs::path& dir) {
    fs::create_directories(dir);
    const std::string command = std::string(PHOTON_RENDER) + " " + arguments + " --no-progress >" +
                                (dir / "stdout").string() + " 2>" + (dir / "stderr").string();
    const int raw = std::system(command.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "stdout"), slurp(dir / "stderr")};
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("photon-render-test-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// A colour PFM's pixels (little-endian), row 0 on top; empty when the header is not "PF W H -1".
struct pfm {
    int width = 0, height = 0;
    std::vector<float> rgb;
};
pfm read_pfm(const fs::path& p) {
    const std::string bytes = slurp(p);
    std::istringstream head(bytes);
    std::string magic;
    pfm out;
    double scale = 0;
    head >> magic >> out.width >> out.height >> scale;
    if (magic != "PF" || !(scale < 0)) return {};
    const std::size_t start = std::size_t(head.tellg()) + 1;
    const std::size_t n = std::size_t(out.width) * std::size_t(out.height) * 3;
    if (bytes.size() != start + 4 * n) return {};
    out.rgb.resize(n);
    for (int row = 0; row < out.height; ++row) // the file runs bottom to top
        std::memcpy(out.rgb.data() + std::size_t(row) * std::size_t(out.width) * 3,
                    bytes.data() + start + std::size_t(out.height - 1 - row) * std::size_t(out.width) * 12,
                    std::size_t(out.width) * 12);
    return out;
}

const std::string scenes = PHOTON_SCENES_DIR;
} // namespace

// scenes/closed-sphere.txt: R = 10, rho = 0.5, Phi = 1 W at the centre, the camera inside:
// L = rho Phi / (4 pi^2 R^2 (1 - rho)) at every pixel. With the box filter over k = 100 of the
// N = 10^4 deposits, each of the 4 gather rays a pixel reads an estimate whose exact law
// tests/render/photon_map_test.cpp derives (knn_bounds.hpp: U ~ Beta(k, N - k + 1), P = Phi / M with
// M the photons emitted, which photon-render prints); each pixel is L_d + rho x their mean, so it
// lies in L_d + rho x the interval with family-wise probability >= 1 - 1e-3 (union bound over the
// 768 pixels x 4 rays). A PFM written upside down or in the wrong byte order, or an image without
// its indirect term (L_d = L / 2 here), fails.
TEST_CASE("photon-render: the closed sphere's radiance read back from the PFM", "[photon-render]") {
    const fs::path dir = scratch("sphere");
    const auto r = run(scenes + "/closed-sphere.txt --width 32 --height 24 --global 10000 --caustic 0 --k 100 "
                                "--max-radius 1000 --filter box --gather 4 --spp 1 --threads 2 --seed 4 --out " +
                           (dir / "sphere.pfm").string(),
                       dir);
    INFO(r.out << r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("maps     shot and built in"));
    CHECK_THAT(r.out, Catch::Contains("render   final gathering, 4 rays"));
    const std::string key = "global   10000 deposits from ";
    const std::size_t at = r.out.find(key);
    REQUIRE(at != std::string::npos);
    const double emitted = std::stod(r.out.substr(at + key.size()));
    const pfm image = read_pfm(dir / "sphere.pfm");
    REQUIRE(image.width == 32);
    REQUIRE(image.height == 24);
    CHECK(fs::file_size(dir / "sphere.png") > 0);
    const double rho = 0.5, phi = 1.0, radius = 10.0;
    const std::size_t k = 100, n = 10'000;
    const double area = 4.0 * std::numbers::pi * radius * radius;
    const double l_direct = rho * phi / (4.0 * std::numbers::pi * std::numbers::pi * radius * radius);
    const double l_total = l_direct / (1.0 - rho);
    const auto e = photon_test::knn_estimate_interval(n, k, rho / std::numbers::pi * double(k) * (phi / emitted) / area,
                                                      1e-3 / (2.0 * 768 * 4));
    const double lo = l_direct + rho * e.lo, hi = l_direct + rho * e.hi;
    double least = 1e300, most = -1e300;
    for (float v : image.rgb) {
        least = std::min(least, double(v));
        most = std::max(most, double(v));
    }
    INFO("L " << l_total << "; interval [" << lo / l_total << ", " << hi / l_total << "] L; pixels in ["
              << least / l_total << ", " << most / l_total << "] L");
    CHECK(least >= lo);
    CHECK(most <= hi);
}

TEST_CASE("photon-render: the same image bytes for 1 and 3 threads, EXR when built with OpenEXR", "[photon-render]") {
    const fs::path dir = scratch("threads");
    const std::string common = scenes + "/cornell-glass.txt --width 24 --height 18 --caustic 3000 --global 3000 "
                                        "--k 20 --gather 2 --spp 1 --seed 9 ";
    const auto one = run(common + "--threads 1 --out " + (dir / "one.pfm").string(), dir);
    const auto three = run(common + "--threads 3 --out " + (dir / "three.pfm").string(), dir);
    REQUIRE(one.status == 0);
    REQUIRE(three.status == 0);
    CHECK(slurp(dir / "one.pfm") == slurp(dir / "three.pfm"));
    CHECK(slurp(dir / "one.png") == slurp(dir / "three.png"));
    const auto exr = run(common + "--out " + (dir / "image.exr").string(), dir);
    if (exr.status == 0) {
        const std::string bytes = slurp(dir / "image.exr");
        REQUIRE(bytes.size() > 4);
        CHECK(bytes.substr(0, 4) == std::string("\x76\x2f\x31\x01", 4)); // OpenEXR's magic number
    } else {
        CHECK(exr.status == 2); // a build without OpenEXR refuses the name, before any work
        CHECK_THAT(exr.err, Catch::Contains("--out"));
    }
}

TEST_CASE("photon-render: bad input exits 2, names the option or FILE:LINE:COLUMN, writes nothing", "[photon-render]") {
    const fs::path dir = scratch("bad");
    const fs::path bad_scene = dir / "bad.txt";
    std::ofstream(bad_scene) << "light l\n{\n  location 1 2 3\n  emissivity 1 1 x\n}\n";
    struct bad_case {
        std::string arguments, named;
    };
    const fs::path out = dir / "out" / "image.pfm";
    fs::create_directories(out.parent_path());
    const std::string good = scenes + "/cornell-glass.txt";
    for (const bad_case& c : std::vector<bad_case>{
             {good + " --caustic -5", "--caustic"},
             {good + " --global -1", "--global"},
             {good + " --k 0", "--k"},
             {good + " --seed -1", "--seed"}, // not wrapped to 2^64 - 1
             {good + " --width 0", "--width"},
             {good + " --spp 0", "--spp"},
             {good + " --max-radius 0", "--max-radius"},
             {good + " --exposure bright", "--exposure"},
             {good + " --out " + (dir / "no" / "such" / "folder" / "x.pfm").string(), "--out"},
             {good + " --out " + (dir / "image.jpg").string(), "--out"},
             {bad_scene.string(), bad_scene.string() + ":4:"},
         }) {
        INFO(c.arguments);
        const auto r = run(c.arguments + (c.arguments.find("--out") == std::string::npos ? " --out " + out.string() : ""), dir);
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Catch::Contains(c.named));
        CHECK(fs::is_empty(out.parent_path()));
    }
}

} // namespace render_test
