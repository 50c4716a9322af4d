// The global photons' Russian roulette: the first hit's outcome (diffuse, mirror, stick) must be
// multinomial with probabilities Kd, Ks, 1 - Kd - Ks (Kd, Ks: means of the material's diffuse and
// specular RGB). The scene is one plane y = 0 and each photon arrives straight down, so after a
// bounce it always escapes: a mirror bounce leaves exactly (0, 1, 0), a diffuse one a random
// direction, a stick stores the photon. The tracer's own `global()` is what is observed.
#include "support/statistical_plan.hpp"
#include "support/tracer_options.hpp"

#include <photon/photon.hpp>
#include <photon/stats/chi_square.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <string>

using namespace photon::test;
using namespace photon::stats;

namespace {
using plane_scene = photon::scene<photon::plane>;
constexpr int photons = 100'000;

struct outcome_counts {
    std::array<double, 3> n{}; // diffuse, mirror, stuck
};

outcome_counts roulette(const photon::material& m, std::uint64_t seed) {
    plane_scene s;
    s.add(photon::plane::through({0, 0, 0}, {0, 1, 0}), s.add_material(m), "plane", "plane");
    s.add_light({"l", {0, 1, 0}, {1, 1, 1}});
    photon::photon_tracer<plane_scene> tracer(s, photon::test::options_with(seed));
    photon::spec_rand rng(seed);
    outcome_counts out;
    for (int i = 0; i < photons; ++i) {
        photon::photon_t p({0, 1, 0}, {0, -1, 0});
        const photon::path_end end = tracer.global(p, rng);
        if (end == photon::path_end::stored) {
            ++out.n[2];
            REQUIRE(p.position().y == 0.0);
        } else {
            REQUIRE(end == photon::path_end::escaped);
            ++out.n[p.direction() == photon::dvec3(0, 1, 0) ? 1 : 0];
        }
    }
    return out;
}

chi_square_result test_against(const outcome_counts& c, double kd, double ks) {
    const double total = c.n[0] + c.n[1] + c.n[2];
    return pearson_chi_square({c.n.begin(), c.n.end()}, {total * kd, total * ks, total * (1.0 - kd - ks)});
}

photon::material make(const char* name, photon::dvec3 diffuse, photon::dvec3 specular) {
    photon::material m;
    m.name = name;
    m.diffuse = diffuse;
    m.specular = specular;
    return m;
}

// Kd + Ks = 1 twice (airball's red and blue), then two with absorption and uneven RGB (the mean
// is what counts).
const photon::material materials[] = {
    make("red: Kd .7, Ks .3", photon::dvec3(.7), photon::dvec3(.3)),
    make("blue: Kd .2, Ks .8", photon::dvec3(.2), photon::dvec3(.8)),
    make("Kd .5, Ks .25 (uneven RGB)", {.9, .5, .1}, {0, .25, .5}),
    make("Kd .1, Ks .05 (uneven RGB)", {.3, 0, 0}, {0, 0, .15}),
};
} // namespace

TEST_CASE("roulette: diffuse / mirror / stick frequencies are Kd, Ks, 1 - Kd - Ks", "[conformance][roulette][chi2]") {
    std::uint64_t seed = 1000;
    for (const photon::material& m : materials) {
        ++seed;
        INFO(m.name << ", seed " << seed << ", " << photons << " photons");
        const outcome_counts c = roulette(m, seed);
        const chi_square_result r = test_against(c, m.kd(), m.ks());
        WARN("roulette " << m.name << ": diffuse " << c.n[0] << ", mirror " << c.n[1] << ", stuck " << c.n[2]
                         << "; chi2 = " << r.statistic << ", dof = " << r.dof << ", p = " << r.p_value);
        CHECK(r.impossible.empty()); // Kd + Ks = 1: not one photon may stick
        CHECK(r.p_value > per_test_alpha());
    }
}

TEST_CASE("roulette: Kd = Ks = 0 sticks every photon at the first hit", "[conformance][roulette]") {
    // airball's green wall and gray floor: deterministic, no statistics needed.
    const outcome_counts c = roulette(make("green", photon::dvec3(0), photon::dvec3(0)), 77);
    CHECK(c.n[2] == photons);
}

TEST_CASE("companion: Kd and Ks swapped fail the roulette test", "[conformance][roulette][companion]") {
    std::uint64_t seed = 1000;
    for (const photon::material& m : materials) {
        ++seed;
        photon::material swapped = m;
        std::swap(swapped.diffuse, swapped.specular);
        INFO(m.name << " with Kd and Ks swapped, seed " << seed);
        const chi_square_result r = test_against(roulette(swapped, seed), m.kd(), m.ks());
        WARN("companion roulette, " << m.name << " swapped: chi2 = " << r.statistic << ", p = " << r.p_value);
        CHECK(r.p_value < companion_p_max());
    }
}
