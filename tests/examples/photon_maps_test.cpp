// photon-shoot --policy jensen and photon-maps as a user runs them: the maps they write, the
// picture of a closed form, and exit status 2 with nothing written on bad arguments.
#include <photon/io/deposit_file.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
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

run_result run(const std::string& program, const std::string& arguments, const fs::path& dir) {
    fs::create_directories(dir);
    const std::string command = program + " " + arguments + " >" + (dir / "stdout").string() + " 2>" +
                                (dir / "stderr").string();
    const int raw = std::system(command.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir / "stdout"), slurp(dir / "stderr")};
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("photon-maps-test-" + name);
    fs::remove_all(dir);
    return dir;
}

const std::string scenes = PHOTON_SCENES_DIR;
} // namespace

TEST_CASE("photon-shoot --policy jensen writes both maps", "[photon-shoot][jensen]") {
    const fs::path dir = scratch("shoot");
    const auto r = run(PHOTON_SHOOT, scenes + "/cornell-glass.txt --policy jensen --caustic 2000 --global 3000 --threads 2 --out " +
                                         (dir / "out").string(), dir);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("caustic  map: "));
    CHECK_THAT(r.out, Catch::Contains("global   map: "));
    const auto caustic = photon::read_deposits(dir / "out" / "caustic-map.txt");
    const auto global = photon::read_deposits(dir / "out" / "global-map.txt");
    CHECK(caustic.size() >= 2000);
    CHECK(global.size() >= 3000);
    for (const auto& d : caustic) REQUIRE(d.caustic());
    std::size_t direct = 0;
    for (const auto& d : global) direct += d.direct();
    CHECK(direct > 0);
    CHECK(direct < global.size()); // indirect deposits too: the paths went on
    for (const char* png : {"caustic-map.png", "global-map.png"}) CHECK(slurp(dir / "out" / png).substr(1, 3) == "PNG");
    fs::remove_all(dir);
}

TEST_CASE("photon-maps draws the closed sphere at its closed-form irradiance", "[photon-maps]") {
    // E = Phi / (4 pi R^2 (1 - rho)) = 1 / (4 pi 100 0.5) everywhere inside. 20,000 deposits from
    // about 10,000 photons: the map's total power has a relative SD of 0.71 / sqrt(10^4) = 0.7 %,
    // the k = 100 estimate a bias of k / (k - 1) = +1 %; 4 % allows 4 SD on top of the bias.
    const fs::path dir = scratch("closed");
    const auto r = run(PHOTON_MAPS, scenes + "/closed-sphere.txt --caustic 0 --global 20000 --max-radius 5 --width 64 "
                                             "--height 48 --threads 2 --out " + (dir / "out").string(), dir);
    REQUIRE(r.status == 0);
    // The global picture's line, printed last: "global   N deposits; 3072 diffuse pixels of 3072,
    // mean E X W/m^2, ..." (the caustic picture's line before it reads mean E 0).
    const std::size_t line = r.out.rfind("diffuse pixels of 3072, mean E ");
    REQUIRE(line != std::string::npos);
    const double e = std::stod(r.out.substr(line + std::string("diffuse pixels of 3072, mean E ").size()));
    const double expected = 1.0 / (4.0 * std::numbers::pi * 100.0 * 0.5);
    INFO(r.out);
    CHECK_THAT(r.out.substr(r.out.rfind('\n', line)), Catch::StartsWith("\nglobal  "));
    CHECK(std::fabs(e / expected - 1.0) < 0.04);
    for (const char* png : {"caustic-irradiance.png", "global-irradiance.png"})
        CHECK(slurp(dir / "out" / png).substr(1, 3) == "PNG");
    fs::remove_all(dir);
}

TEST_CASE("photon-maps refuses bad arguments before any work", "[photon-maps]") {
    const fs::path dir = scratch("bad");
    fs::create_directories(dir);
    std::ofstream(dir / "file") << "x";
    for (const std::string& args : {scenes + "/closed-sphere.txt --k 0", scenes + "/nosuch.txt",
                                   scenes + "/closed-sphere.txt --out " + (dir / "file" / "sub").string(),
                                   scenes + "/closed-sphere.txt --global-decades 0",
                                   scenes + "/closed-sphere.txt --seed -1"}) { // -1 must not wrap to 2^64 - 1
        INFO(args);
        const auto r = run(PHOTON_MAPS, args, dir / "run");
        CHECK(r.status == 2);
        CHECK_FALSE(r.err.empty());
        CHECK_FALSE(fs::exists(dir / "file" / "sub"));
    }
    fs::remove_all(dir);
}
