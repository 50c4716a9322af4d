// photon-check's logic on airball: it passes the library's own spec output at other seeds, fails
// the physical bundle's output and photons moved off the surfaces, decides the tolerance exactly,
// and names the likely cause of each known mistake of public implementations (simulated in
// mistakes.hpp). Family level 0.001 (the tool's default), reference seed 1, file seeds below.
#include "judge.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using photon::dvec3;
namespace check = photon::check;
namespace test = photon::test;

namespace {

double smallest_p(const check::check_result& r) {
    double p = 1.0;
    for (const auto& t : r.tests) p = std::min(p, t.outcome.p_value);
    return p;
}

} // namespace

TEST_CASE("the on-surface decision is exact at the tolerance", "[check][tolerance]") {
    const auto surfaces = check::surfaces_of(test::airball());
    const auto& floor = surfaces[2];  // y = -0.2
    const auto& glass = surfaces[5];  // centre (4, 2, -1), radius 2
    REQUIRE(floor.name == "floor");
    REQUIRE(glass.name == "vitreous");
    int on = 0, off = 0;
    // Floor: (1, y, 1), tolerance 1e-5; y + 0.2 is exact in double (Sterbenz), so the exact
    // answer is the double comparison.
    double y = -0.2 + 1e-5;
    for (int k = 0; k < 4; ++k) y = std::nextafter(y, -1.0);
    for (int k = 0; k < 8; ++k, y = std::nextafter(y, 1.0)) {
        const dvec3 x(1.0, y, 1.0);
        const bool expected = y - (-0.2) <= 1e-5;
        INFO("y = " << y);
        CHECK(check::on_surface(floor, x) == expected);
        (expected ? on : off)++;
    }
    // Sphere top: (4, t, -1), |x - c| - r = (t - 2) - 2, both steps exact.
    double t = 4.0 + check::tolerance(dvec3(4.0, 4.0, -1.0));
    for (int k = 0; k < 4; ++k) t = std::nextafter(t, 0.0);
    for (int k = 0; k < 8; ++k, t = std::nextafter(t, 10.0)) {
        const dvec3 x(4.0, t, -1.0);
        const bool expected = (t - 2.0) - 2.0 <= check::tolerance(x);
        INFO("t = " << t);
        CHECK(check::on_surface(glass, x) == expected);
        (expected ? on : off)++;
    }
    CHECK(on > 0);
    CHECK(off > 0);
}

TEST_CASE("the spec tracer with no mistakes is the library's spec tracer", "[check][mistakes]") {
    const auto library = test::library_run<photon::spec_bundle>(test::airball_scene(), 3000, 9);
    const auto copy = test::mistaken_run({}, 3000, 9);
    CHECK(library.caustic == copy.caustic);
    CHECK(library.global == copy.global);
}

TEST_CASE("the policy mistakes are the library's tracer over those policies, alone and combined", "[check][mistakes]") {
    // mistaken_run picks them from a value; the library's tracer takes them as types.
    using snell = photon::spec_bundle::with_refraction<test::course_snell_refraction>;
    using downward = photon::spec_bundle::with_directions<test::downward_directions>;
    using both = snell::with_directions<test::downward_directions>;
    const test::front_blind_scene<test::check_scene> blind(test::airball_scene());
    const auto same = [](const test::photon_files& a, const test::photon_files& b) {
        return a.caustic == b.caustic && a.global == b.global;
    };
    CHECK(same(test::mistaken_run({.snell_refraction = true}, 3000, 9), test::library_run<snell>(test::airball_scene(), 3000, 9)));
    CHECK(same(test::mistaken_run({.downward_emission = true}, 3000, 9),
               test::library_run<downward>(test::airball_scene(), 3000, 9)));
    CHECK(same(test::mistaken_run({.front_plane_hits_ignored = true}, 3000, 9),
               test::library_run<photon::spec_bundle>(blind, 3000, 9)));
    CHECK(same(test::mistaken_run({.snell_refraction = true, .downward_emission = true, .front_plane_hits_ignored = true},
                                  3000, 9),
               test::library_run<both>(blind, 3000, 9)));
}

TEST_CASE("photon-check passes the library's spec output at other seeds", "[check][pass]") {
    for (std::uint64_t seed : {2u, 3u, 4u, 5u}) {
        const auto files = test::library_run<photon::spec_bundle>(test::airball_scene(), 30'000, seed);
        const auto report = test::judge_shared(files);
        INFO("file seed " << seed << ", reference seed " << test::reference_seed << "\n" << check::text_report(report));
        CHECK(report.pass);
        CHECK(report.caustic.off_surface == 0);
        CHECK(report.global.off_surface == 0);
        CHECK(report.causes.empty());
        CHECK(smallest_p(report) >= report.per_test_level);
        std::printf("spec seed %llu vs seed 1: smallest p %.3g (per-test level %.3g)\n",
                    static_cast<unsigned long long>(seed), smallest_p(report), report.per_test_level);
    }
}

TEST_CASE("photon-check accepts files written with 6 significant digits", "[check][tolerance]") {
    auto files = test::library_run<photon::spec_bundle>(test::airball_scene(), 20'000, 6);
    for (auto* v : {&files.caustic, &files.global})
        for (dvec3& x : *v)
            for (int k = 0; k < 3; ++k) {
                char text[32];
                std::snprintf(text, sizeof text, "%g", x[k]);
                x[k] = std::strtod(text, nullptr);
            }
    const auto report = test::judge_shared(files);
    INFO(check::text_report(report));
    CHECK(report.caustic.off_surface == 0);
    CHECK(report.global.off_surface == 0);
    CHECK(report.pass);
}

TEST_CASE("photon-check fails photons moved off the surfaces", "[check][fail]") {
    auto files = test::library_run<photon::spec_bundle>(test::airball_scene(), 30'000, 7);
    const auto surfaces = check::surfaces_of(test::airball());
    // Every 1000th global photon moved 3 tolerances along its surface's normal; every 1000th
    // caustic photon half a tolerance (still on).
    std::size_t moved = 0;
    for (std::size_t i = 0; i < files.global.size(); i += 1000, ++moved) {
        dvec3& x = files.global[i];
        const auto s = check::surface_of(surfaces, x);
        REQUIRE(s != check::no_surface);
        const dvec3 n = surfaces[s].is_plane() ? surfaces[s].unit_normal : glm::normalize(x - surfaces[s].point);
        x += 3.0 * check::tolerance(x) * n;
    }
    for (std::size_t i = 0; i < files.caustic.size(); i += 1000) {
        dvec3& x = files.caustic[i];
        const auto s = check::surface_of(surfaces, x);
        const dvec3 n = surfaces[s].is_plane() ? surfaces[s].unit_normal : glm::normalize(x - surfaces[s].point);
        x += 0.5 * check::tolerance(x) * n;
    }
    const auto report = test::judge_shared(files);
    INFO(check::text_report(report));
    CHECK_FALSE(report.pass);
    CHECK(report.global.off_surface == moved);
    CHECK(report.caustic.off_surface == 0);
    REQUIRE(!report.reasons.empty());
    CHECK(report.reasons.front().find("lie on no surface") != std::string::npos);
    CHECK(check::text_report(report).find("off every surface") != std::string::npos);
    REQUIRE(report.global.first_off.size() == 5);
    CHECK(report.global.first_off.front().line == 1);  // the first moved photon is line 1
}

TEST_CASE("photon-check fails the physical bundle's output", "[check][fail]") {
    const auto files = test::library_run<photon::physical_bundle>(test::airball_scene(), 30'000, 2);
    const auto report = test::judge_shared(files);
    INFO(check::text_report(report));
    std::printf("physical bundle, seed 2:\n");
    test::print_features(report);
    CHECK_FALSE(report.pass);
    CHECK(report.caustic.off_surface + report.global.off_surface == 0);
    // Rejected by a wide margin, on both kinds.
    std::size_t rejected = 0;
    for (const auto& t : report.tests) rejected += t.rejected;
    CHECK(rejected >= 5);
    CHECK(smallest_p(report) < 1e-6 * report.per_test_level);
    // It refracts with Snell's law, and the report says so.
    REQUIRE(report.causes.size() == 1);
    CHECK(report.causes.front().what == check::mistake::snell_refraction);
}

namespace {

struct mistake_case {
    const char* name;
    check::mistake expected;
    test::photon_files (*make)(std::size_t n, std::uint64_t seed);
    std::size_t photons;
};

test::photon_files snell(std::size_t n, std::uint64_t seed) {
    return test::mistaken_run({.snell_refraction = true}, n, seed);
}
test::photon_files downward(std::size_t n, std::uint64_t seed) {
    return test::mistaken_run({.downward_emission = true}, n, seed);
}
test::photon_files front_blind(std::size_t n, std::uint64_t seed) {
    return test::mistaken_run({.front_plane_hits_ignored = true}, n, seed);
}
test::photon_files opaque_first(std::size_t n, std::uint64_t seed) {
    return test::mistaken_run({.opaque_first_hit_sticks = true}, n, seed);
}
test::photon_files negated(std::size_t n, std::uint64_t seed) {
    return test::mistaken_run({.negated_reflect = true}, n, seed);
}
// The cap a public implementation used (`dis > 100`), tested before the segment is added.
test::photon_files capped(std::size_t n, std::uint64_t seed) {
    return test::mistaken_run({.distance_cap_before_segment = 100.0}, n, seed);
}

} // namespace

TEST_CASE("photon-check names the likely cause of each known mistake", "[check][mistakes]") {
    const mistake_case cases[] = {
        {"Snell's law instead of the sign change", check::mistake::snell_refraction, snell, 30'000},
        {"photons emitted downward only", check::mistake::downward_emission, downward, 30'000},
        {"plane hits at z > 0 ignored", check::mistake::front_plane_hits_ignored, front_blind, 30'000},
        {"caustic photons stored at an opaque first hit", check::mistake::opaque_first_hit, opaque_first, 30'000},
        {"negated reflect()", check::mistake::negated_reflect, negated, 30'000},
        {"distance cap 100 before the segment", check::mistake::distance_cap, capped, 50'000},
    };
    for (const auto& c : cases) {
        const auto report = test::judge_shared(c.make(c.photons, 11));
        INFO(c.name << " (" << c.photons << " photons of each kind, seed 11)\n" << check::text_report(report));
        CHECK_FALSE(report.pass);
        REQUIRE(report.causes.size() == 1);
        CHECK(report.causes.front().what == c.expected);
        // Wide margins: some test rejects at a thousandth of its level, and the signature's
        // |z| is at least 1.5 times the naming threshold of 4.
        CHECK(smallest_p(report) < 1e-3 * report.per_test_level);
        std::printf("%-46s smallest p %.3g (level %.3g); %s\n", c.name, smallest_p(report), report.per_test_level,
                    report.causes.front().evidence.c_str());
        test::print_features(report);
        const auto& evidence = report.causes.front().evidence;
        const auto at = evidence.find("(z = ");
        REQUIRE(at != std::string::npos);
        CHECK(std::fabs(std::stod(evidence.substr(at + 5))) >= 6.0);
    }
}
