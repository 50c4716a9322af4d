// Statistical conformance of the direction samplers: the spec's "hemisphere" routine (arcsine law
// in y, uniform azimuth), the physical bundle's uniform sphere and cosine hemisphere. Each
// chi-square test is over equal-solid-angle bins (see support/sphere_bins.hpp), is one of the
// `tests_in_run` tests of the Sidak plan (support/statistical_plan.hpp), and has a companion
// that runs the same test on a wrong model and must reject it by a wide margin.
#include "support/sphere_bins.hpp"
#include "support/statistical_plan.hpp"

#include <photon/random/directions.hpp>
#include <photon/random/glibc_rand.hpp>
#include <photon/random/pcg32.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>

using namespace photon::test;
using namespace photon::stats;

namespace {
constexpr int samples = 400'000; // ~420 a cell on the 40 x 24 grid; the poles' cells hold more
constexpr int bands = 40, sectors = 24;

void report(const char* what, const chi_square_result& r) {
    WARN(what << ": chi2 = " << r.statistic << ", dof = " << r.dof << ", p = " << r.p_value
              << " (cells " << r.cells << ", after pooling " << r.pooled_cells << "); level "
              << per_test_alpha());
}

template <class Sample>
sphere_histogram histogram_of(Sample sample, glm::dvec3 axis, double lo = -1.0, double hi = 1.0) {
    sphere_histogram h(axis, bands, sectors, lo, hi);
    for (int i = 0; i < samples; ++i) h.add(sample());
    return h;
}
} // namespace

TEST_CASE("spec direction: dir and vup are orthonormal, |dir + vup| = sqrt(2)", "[conformance][directions]") {
    // In exact arithmetic |dir + vup|^2 = 2 (both unit, orthogonal). In double each component is a
    // sum of two products of correctly rounded sin/cos values: a few ulps, so |length - sqrt 2|
    // stays under 8 eps. The normalised result must equal (-sinA cos phi, sin phi, cosA cos phi),
    // phi = E + pi/4, the closed form spec-notes gives, replayed from the same random numbers.
    const std::uint64_t seed = 11;
    INFO("seed " << seed);
    photon::spec_rand rng(seed), replay(seed);
    double worst_length = 0.0, worst_form = 0.0;
    for (int i = 0; i < 100'000; ++i) {
        const photon::dvec3 v = photon::genrand_hemisphere(rng);
        worst_length = std::fmax(worst_length, std::fabs(glm::length(v) - std::numbers::sqrt2));
        const double a = photon::genrand(replay, 0.0, 2.0 * std::numbers::pi);
        const double e = photon::genrand(replay, 0.0, 2.0 * std::numbers::pi);
        const double phi = e + std::numbers::pi / 4.0;
        const photon::dvec3 form{-std::sin(a) * std::cos(phi), std::sin(phi), std::cos(a) * std::cos(phi)};
        worst_form = std::fmax(worst_form, glm::length(glm::normalize(v) - form));
    }
    WARN("spec direction: max | |dir+vup| - sqrt2 | = " << worst_length << ", max |unit - closed form| = " << worst_form);
    CHECK(worst_length <= 8 * std::numeric_limits<double>::epsilon());
    CHECK(worst_form <= 16 * std::numeric_limits<double>::epsilon());
}

TEST_CASE("spec direction: y follows the arcsine law, the azimuth is uniform", "[conformance][directions][chi2]") {
    const std::uint64_t seed = 20240601;
    INFO("seed " << seed << ", " << samples << " samples");
    photon::spec_rand rng(seed);
    const photon::spec_directions spec;
    const auto h = histogram_of([&] { return spec.emit(rng); }, {0, 1, 0});
    const auto y = h.axial(arcsine_cdf), azimuth = h.azimuth(arcsine_cdf), joint = h.joint(arcsine_cdf);
    report("spec direction, y marginal vs arcsine", y);
    report("spec direction, azimuth marginal vs uniform", azimuth);
    report("spec direction, joint (y, azimuth)", joint);
    CHECK(y.p_value > per_test_alpha());
    CHECK(azimuth.p_value > per_test_alpha());
    CHECK(joint.p_value > per_test_alpha());
}

TEST_CASE("companion: uniform-sphere directions fail the spec-direction test", "[conformance][directions][companion]") {
    const std::uint64_t seed = 20240601;
    INFO("seed " << seed);
    photon::pcg32 rng(seed);
    const auto h = histogram_of([&] { return photon::uniform_sphere(rng); }, {0, 1, 0});
    const auto y = h.axial(arcsine_cdf), joint = h.joint(arcsine_cdf);
    report("companion: uniform sphere vs arcsine, y marginal", y);
    report("companion: uniform sphere vs arcsine, joint", joint);
    CHECK(y.p_value < companion_p_max());
    CHECK(joint.p_value < companion_p_max());
    // And the hemisphere one might expect of the name (cosine about +y) fails too.
    const auto hc = histogram_of([&] { return photon::cosine_hemisphere(rng, {0, 1, 0}); }, {0, 1, 0});
    const auto c = hc.joint(arcsine_cdf);
    report("companion: cosine hemisphere about +y vs arcsine, joint", c);
    CHECK(c.p_value < companion_p_max());
}

TEST_CASE("uniform sphere: equal counts in equal-solid-angle cells", "[conformance][directions][chi2]") {
    const std::uint64_t seed = 31337;
    INFO("seed " << seed << ", " << samples << " samples");
    photon::pcg32 rng(seed);
    const photon::physical_directions physical;
    const auto h = histogram_of([&] { return physical.emit(rng); }, {0, 0, 1});
    const auto joint = h.joint(uniform_sphere_cdf);
    report("uniform sphere, joint (z, azimuth)", joint);
    CHECK(joint.p_value > per_test_alpha());
}

TEST_CASE("companion: spec directions fail the uniform-sphere test", "[conformance][directions][companion]") {
    const std::uint64_t seed = 31337;
    INFO("seed " << seed);
    photon::spec_rand rng(seed);
    const photon::spec_directions spec;
    // About y, the spec routine's own axis, where it crowds the poles.
    const auto h = histogram_of([&] { return spec.emit(rng); }, {0, 1, 0});
    const auto joint = h.joint(uniform_sphere_cdf);
    report("companion: spec directions vs uniform sphere, joint", joint);
    CHECK(joint.p_value < companion_p_max());
}

TEST_CASE("cosine hemisphere: density cos(theta)/pi about the normal", "[conformance][directions][chi2]") {
    const std::uint64_t seed = 4242;
    INFO("seed " << seed << ", " << samples << " samples per normal");
    // +z, -z (where Duff et al.'s frame switches sign) and a tilted normal.
    const glm::dvec3 normals[] = {{0, 0, 1}, {0, 0, -1}, glm::normalize(glm::dvec3(3, -1, 0.5))};
    photon::pcg32 rng(seed);
    const photon::physical_directions physical;
    for (const auto& n : normals) {
        INFO("normal (" << n.x << ", " << n.y << ", " << n.z << ")");
        // physical_directions::diffuse turns toward the side the photon came from: an incoming
        // direction against n makes n the side.
        const auto h = histogram_of([&] { return physical.diffuse(rng, n, -n); }, n, 0.0, 1.0);
        CHECK(h.outside() == 0); // never below the surface
        const auto joint = h.joint(cosine_cdf);
        report("cosine hemisphere, joint (cos theta, azimuth)", joint);
        CHECK(joint.p_value > per_test_alpha());
    }
}

TEST_CASE("physical diffuse bounces leave on the side the photon came from", "[conformance][directions]") {
    photon::pcg32 rng(5);
    const photon::physical_directions physical;
    const glm::dvec3 n{0, 1, 0};
    for (int i = 0; i < 10'000; ++i) {
        CHECK(glm::dot(physical.diffuse(rng, n, {0.3, -0.9, 0.1}), n) >= 0.0); // arrived from above
        CHECK(glm::dot(physical.diffuse(rng, n, {0.3, 0.9, 0.1}), n) <= 0.0);  // arrived from below
    }
}

TEST_CASE("companion: uniform-hemisphere directions fail the cosine test", "[conformance][directions][companion]") {
    const std::uint64_t seed = 4242;
    INFO("seed " << seed);
    photon::pcg32 rng(seed);
    const glm::dvec3 n{0, 0, 1};
    const auto h = histogram_of(
        [&] {
            const photon::dvec3 w = photon::uniform_sphere(rng);
            return glm::dot(w, n) < 0.0 ? -w : w;
        },
        n, 0.0, 1.0);
    const auto joint = h.joint(cosine_cdf);
    report("companion: uniform hemisphere vs cosine, joint", joint);
    CHECK(joint.p_value < companion_p_max());
    // The right test of a uniform hemisphere accepts it: the companion's rejection is the model's.
    const auto control = h.joint(uniform_hemisphere_cdf);
    report("control: uniform hemisphere vs its own law, joint", control);
    CHECK(control.p_value > per_test_alpha());
}
