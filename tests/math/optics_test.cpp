// Reflection, both refraction conventions, total internal reflection, Fresnel, and the spawn offset.
#include <photon/math/optics.hpp>
#include <photon/trace/refraction.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

using photon::dvec3;

namespace {
dvec3 at_angle(double degrees) { // incident at `degrees` from the -y normal, travelling down
    const double a = degrees * std::numbers::pi / 180.0;
    return {std::sin(a), -std::cos(a), 0.0};
}
} // namespace

TEST_CASE("reflect mirrors about the normal, from either side", "[optics]") {
    const dvec3 u = glm::normalize(dvec3(1, -1, 0));
    const dvec3 n(0, 1, 0);
    CHECK(photon::reflect(u, n) == glm::normalize(dvec3(1, 1, 0)));
    CHECK(photon::reflect(u, -n) == photon::reflect(u, n));
}

TEST_CASE("Snell's law: sin ratio is eta, the result is unit and crosses the surface", "[optics]") {
    const dvec3 n(0, 1, 0);
    for (double degrees : {0.0, 10.0, 30.0, 60.0, 85.0}) {
        const dvec3 u = at_angle(degrees);
        const auto t = photon::refract_snell(u, n, 1.0 / 1.5);
        REQUIRE(t);
        CHECK(glm::length(*t) == Approx(1.0));
        CHECK(t->y < 0.0);
        CHECK(t->x == Approx(u.x / 1.5).margin(1e-15)); // sin(theta_t) = sin(theta_i) / 1.5
    }
}

TEST_CASE("Snell's law with eta = 1 leaves the direction unchanged", "[optics]") {
    const dvec3 u = glm::normalize(dvec3(0.3, -0.9, 0.2));
    const auto t = photon::refract_snell(u, dvec3(0, 1, 0), 1.0);
    REQUIRE(t);
    CHECK(glm::length(*t - u) < 1e-15);
}

TEST_CASE("total internal reflection is nullopt past the critical angle, in both conventions", "[optics]") {
    const dvec3 n(0, 1, 0);
    const double eta = 1.5;                                  // leaving glass
    const double critical = std::asin(1.0 / eta) * 180.0 / std::numbers::pi; // 41.81 degrees
    CHECK(photon::refract_snell(at_angle(critical - 0.01), n, eta));
    CHECK_FALSE(photon::refract_snell(at_angle(critical + 0.01), n, eta));
    CHECK(photon::refract_spec(at_angle(critical - 0.01), n, eta));
    CHECK_FALSE(photon::refract_spec(at_angle(critical + 0.01), n, eta));
}

TEST_CASE("the spec convention changes the middle term's sign", "[optics]") {
    // eta (u + (u.n) n) - cos_theta_t n, normalised: at eta = 1 the normal component of u triples.
    const dvec3 n(0, 1, 0);
    const dvec3 u = at_angle(45.0);
    const auto t = photon::refract_spec(u, n, 1.0);
    REQUIRE(t);
    const dvec3 expected = glm::normalize(dvec3(u.x, 3.0 * u.y, 0.0));
    CHECK(glm::length(*t - expected) < 1e-15);
    // ... so it bends toward the normal where Snell's law would not bend at all.
    CHECK(std::abs(t->x) < std::abs(u.x));
}

TEST_CASE("the spec refraction policy: n1/ior entering about N, n1*ior leaving about -N", "[optics]") {
    const photon::spec_refraction spec;
    const dvec3 outward(0, 1, 0);
    const dvec3 in = at_angle(30.0);  // travelling down onto an upward normal: entering
    const auto entering = spec.transmit(in, outward, 1.5);
    REQUIRE(entering);
    CHECK(*entering == *photon::refract_spec(in, outward, photon::course_outside_index / 1.5));
    const dvec3 out = -at_angle(30.0); // travelling up through the upward normal: leaving
    const auto leaving = spec.transmit(out, outward, 1.5);
    REQUIRE(leaving);
    CHECK(*leaving == *photon::refract_spec(out, -outward, photon::course_outside_index * 1.5));
}

TEST_CASE("the Snell policy: relative index, TIR when leaving a dense glass", "[optics]") {
    const photon::snell_refraction snell;
    const dvec3 outward(0, 1, 0);
    CHECK(snell.transmit(-at_angle(40.0), outward, 1.5));        // below 41.8 degrees: out
    CHECK_FALSE(snell.transmit(-at_angle(43.0), outward, 1.5));  // above: reflected
    // Leaving ior 1.000293 into vacuum: critical angle asin(1/1.000293) = 88.61 degrees.
    CHECK(snell.transmit(-at_angle(88.5), outward, 1.000293));
    CHECK_FALSE(snell.transmit(-at_angle(88.7), outward, 1.000293));
}

TEST_CASE("Fresnel reflectance: 4% at normal incidence on glass, 1 at TIR", "[optics]") {
    CHECK(photon::fresnel_dielectric(1.0, 1.0 / 1.5) == Approx(0.04));
    CHECK(photon::fresnel_dielectric(std::cos(0.8), 1.5) == 1.0);
    CHECK(photon::fresnel_dielectric(1.0, 1.0) == Approx(0.0).margin(1e-15));
}

TEST_CASE("spawn_origin moves off the surface to the side the new direction goes", "[optics]") {
    const dvec3 p(3, -0.2, -7), n(0, 1, 0);
    const dvec3 up = photon::spawn_origin(p, n, dvec3(0.1, 0.5, 0));
    const dvec3 down = photon::spawn_origin(p, n, dvec3(0.1, -0.5, 0));
    CHECK(up.y > p.y);
    CHECK(down.y < p.y);
    CHECK(up.y - p.y < 1e-9); // a small margin: 2^-36 of the largest coordinate
}

TEST_CASE("Snell's law with eta = 1 at grazing incidence keeps the normal component", "[optics]") {
    // cos(theta_i) = 1e-12: the radicand must be c^2 = 1e-24, not 1 - (1 - c^2) = 0, or the
    // result loses its normal component and leaves the surface 1e-12 off u.
    const double c = 1e-12;
    const dvec3 u = glm::normalize(dvec3(std::sqrt(1 - c * c), -c, 0.0));
    const auto t = photon::refract_snell(u, dvec3(0, 1, 0), 1.0);
    REQUIRE(t);
    CHECK(t->y < 0.0);
    CHECK(glm::length(*t - u) < 4 * std::numeric_limits<double>::epsilon() * c + 1e-30);
}
