// The spec RNG against the C library's rand(), the spec direction routine's exact facts, and the
// physical RNG's keyed streams. (The distributions are tested in tests/conformance.)
#include <photon/random/directions.hpp>
#include <photon/random/glibc_rand.hpp>
#include <photon/random/pcg32.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <cstdlib>
#include <set>

TEST_CASE("glibc_rand gives the C library's rand() sequence after the same srand", "[random]") {
    // This machine's C library is glibc: rand() itself is the oracle.
    for (unsigned seed : {0u, 1u, 2u, 42u, 12345u, 2147483647u, 2147483648u, 4294967295u}) {
        INFO("seed " << seed);
        std::srand(seed);
        photon::glibc_rand ours(seed);
        int first_mismatch = -1;
        for (int i = 0; i < 200000 && first_mismatch < 0; ++i)
            if (ours() != std::rand()) first_mismatch = i;
        CHECK(first_mismatch == -1);
    }
}

TEST_CASE("glibc_rand's default seed is 1, like rand() without srand", "[random]") {
    photon::glibc_rand a, b(1);
    for (int i = 0; i < 100; ++i) CHECK(a() == b());
}

TEST_CASE("spec_rand's uniform() is rand() / RAND_MAX", "[random]") {
    photon::spec_rand u(7);
    photon::glibc_rand r(7);
    for (int i = 0; i < 1000; ++i) CHECK(u.uniform() == double(r()) / double(RAND_MAX));
}

TEST_CASE("genrand(lo, hi) is uniform() * hi + lo, as the assignment writes it", "[random]") {
    photon::spec_rand a(3), b(3);
    for (int i = 0; i < 100; ++i) {
        const double u = b.uniform();
        CHECK(photon::genrand(a, 2.0, 5.0) == u * 5.0 + 2.0); // lands in [2, 7], not [2, 5]
    }
}

TEST_CASE("the spec direction routine's dir + vup has length sqrt(2)", "[random]") {
    photon::spec_rand rng(11);
    double worst = 0.0;
    for (int i = 0; i < 100000; ++i)
        worst = std::max(worst, std::abs(glm::length(photon::genrand_hemisphere(rng)) - std::sqrt(2.0)));
    INFO("largest deviation " << worst);
    CHECK(worst < 8 * std::numeric_limits<double>::epsilon()); // a few roundings of sin, cos, +, sqrt
}

TEST_CASE("the spec direction is (-sinA cos phi, sin phi, cosA cos phi) with phi = E + pi/4", "[random]") {
    photon::spec_rand rng(5), replay(5);
    for (int i = 0; i < 1000; ++i) {
        const photon::dvec3 d = glm::normalize(photon::genrand_hemisphere(rng));
        const double a = photon::genrand(replay, 0.0, 2.0 * std::numbers::pi);
        const double phi = photon::genrand(replay, 0.0, 2.0 * std::numbers::pi) + std::numbers::pi / 4.0;
        const photon::dvec3 expected{-std::sin(a) * std::cos(phi), std::sin(phi), std::cos(a) * std::cos(phi)};
        CHECK(glm::length(d - expected) < 1e-14);
    }
}

TEST_CASE("pcg32 keyed streams differ by light and by index, and replay", "[random]") {
    std::set<std::uint32_t> firsts;
    for (std::uint32_t light = 0; light < 4; ++light)
        for (std::uint64_t index = 0; index < 256; ++index) firsts.insert(photon::pcg32::keyed(9, light, index).next());
    CHECK(firsts.size() >= 1020); // 1024 streams; a collision of first words has odds ~1e-4
    auto a = photon::pcg32::keyed(9, 1, 77), b = photon::pcg32::keyed(9, 1, 77);
    for (int i = 0; i < 100; ++i) CHECK(a.next() == b.next());
    auto c = photon::pcg32::keyed(10, 1, 77);
    CHECK(photon::pcg32::keyed(9, 1, 77).next() != c.next());
}

TEST_CASE("pcg32 uniform() is at least 0 and below 1", "[random]") {
    photon::pcg32 rng(1);
    double lo = 1.0, hi = 0.0;
    for (int i = 0; i < 100000; ++i) {
        const double u = rng.uniform();
        lo = std::min(lo, u);
        hi = std::max(hi, u);
    }
    CHECK(lo >= 0.0);
    CHECK(hi < 1.0);
    CHECK(lo < 1e-3);
    CHECK(hi > 1.0 - 1e-3);
}

TEST_CASE("cosine_hemisphere stays on the normal's side, frames are orthonormal", "[random]") {
    photon::pcg32 rng(2);
    for (const photon::dvec3 n : {photon::dvec3(0, 0, 1), photon::dvec3(0, 0, -1),
                                  glm::normalize(photon::dvec3(1, -2, 0.3))}) {
        const auto f = photon::frame::around(n);
        CHECK(std::abs(glm::dot(f.t, f.b)) < 1e-15);
        CHECK(std::abs(glm::dot(f.t, f.n)) < 1e-15);
        CHECK(glm::length(f.t) == Approx(1.0));
        for (int i = 0; i < 1000; ++i) CHECK(glm::dot(photon::cosine_hemisphere(rng, n), n) >= 0.0);
    }
}
