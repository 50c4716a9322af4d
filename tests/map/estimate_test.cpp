// The radiance estimate: each filter's kernel integrates to 1; on a plane lit by a point light the
// irradiance estimate agrees with the closed form E = I cos(theta) / d^2 within the bias and the
// variance derived for a k-nearest estimate (and a wrong reference, without the cosine, is
// rejected by the same criterion); the same-side rule, f's directions, and the rule for fewer than
// k deposits.
#include <photon/core/deposit.hpp>
#include <photon/map/radiance_estimate.hpp>
#include <photon/random/directions.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/stats/distributions.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using photon::dvec3;

namespace {

constexpr double pi = std::numbers::pi;

/// Simpson's rule for integral_a^b g with n (even) intervals.
template <class G>
double integrate(G&& g, double a, double b, int n = 20'000) {
    const double h = (b - a) / n;
    double s = g(a) + g(b);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * g(a + i * h);
    return s * h / 3.0;
}

/// integral_0^r K(d, r) 2 pi d dd.
template <class Filter>
double kernel_integral(const Filter& f, double r) {
    return integrate([&](double d) { return f.kernel(d * d, r * r) * 2 * pi * d; }, 0.0, r);
}

/// The direct deposits of an isotropic point light of power phi at height h above the plane z = 0
/// (normal +z): `emitted` directions drawn uniformly on the sphere with pcg32(seed); those going
/// down hit the plane; each carries phi / emitted.
std::vector<photon::deposit> point_light_deposits(std::size_t emitted, std::uint64_t seed, double h, double phi,
                                                  double side = 1.0) {
    photon::pcg32 rng(seed);
    std::vector<photon::deposit> out;
    const float power = static_cast<float>(phi / double(emitted));
    for (std::size_t i = 0; i < emitted; ++i) {
        const dvec3 w = photon::uniform_sphere(rng);
        if (!(w.z * side < 0)) continue; // goes away from the plane
        const double t = -side * h / w.z;
        photon::deposit d;
        d.position = {t * w.x, t * w.y, 0.0};
        d.direction = glm::vec3(w);
        d.normal = {0.0f, 0.0f, 1.0f};
        d.power = glm::vec3(power);
        out.push_back(d);
    }
    return out;
}

/// E = I cos(theta) / d^2 at (x, y, 0), the light at (0, 0, h) with intensity I.
double irradiance(double intensity, double h, double x, double y) {
    const double d2 = x * x + y * y + h * h;
    return intensity * h / (d2 * std::sqrt(d2));
}

/// The expected relative bias and standard deviation of a k-nearest estimate with this filter
/// where the photon density is locally uniform (Poisson with intensity lambda): with r the k-th
/// distance, G = lambda pi r^2 ~ Gamma(k, 1), and given r the k - 1 nearer photons are uniform on
/// the disc, so u = d^2 / r^2 ~ U(0, 1) and each weighs w(u) = pi r^2 K, mean 1, variance v; the
/// k-th weighs c = pi r^2 K(r, r). The estimate over the truth is (S + c) / G, S the sum of the
/// k - 1 weights: mean 1 + c / (k - 1) (E[1/G] = 1/(k-1)); second moment
/// ((k-1) v + (k-1+c)^2) / ((k-1)(k-2)) (E[1/G^2] = 1/((k-1)(k-2))). Box: c = 1, v = 0 (the
/// familiar k/(k-1) bias); Simpson: c = 0 (unbiased), v = 4/5.
template <class Filter>
std::pair<double, double> expected_bias_and_sigma(const Filter& f, double k) {
    const double c = pi * f.kernel(1.0, 1.0);
    const double mean_w = integrate([&](double u) { return pi * f.kernel(u, 1.0); }, 0.0, 1.0);
    const double v = integrate([&](double u) { return std::pow(pi * f.kernel(u, 1.0), 2); }, 0.0, 1.0) - mean_w * mean_w;
    const double bias = c / (k - 1);
    const double second = ((k - 1) * v + (k - 1 + c) * (k - 1 + c)) / ((k - 1) * (k - 2));
    return {bias, std::sqrt(second - (1 + bias) * (1 + bias))};
}

} // namespace

TEST_CASE("each filter's kernel integrates to 1 over its disc", "[map][estimate]") {
    for (const double r : {0.01, 0.37, 2.5}) {
        INFO("r = " << r);
        CHECK(kernel_integral(photon::box_filter{}, r) == Approx(1.0).epsilon(1e-9));
        CHECK(kernel_integral(photon::simpson_filter{}, r) == Approx(1.0).epsilon(1e-9));
        for (const double kc : {1.0, 1.1, 2.0, 10.0}) {
            INFO("cone k = " << kc);
            CHECK(kernel_integral(photon::cone_filter{kc}, r) == Approx(1.0).epsilon(1e-7));
        }
    }
    // Companion: the cone without its normalisation 1 - 2/(3k) integrates to that factor, not 1.
    const auto bare_cone = [](double d, double r) { return (1 - d / (1.1 * r)) / (pi * r * r) * 2 * pi * d; };
    CHECK(integrate([&](double d) { return bare_cone(d, 0.37); }, 0.0, 0.37) ==
          Approx(1 - 2 / (3 * 1.1)).epsilon(1e-9));
}

TEST_CASE("irradiance estimate of a point-lit plane agrees with I cos / d^2 within its bias and variance",
          "[map][estimate]") {
    // 10^5 photons from a light of power 4 pi W (I = 1 W/sr) at height 1 over the plane z = 0,
    // estimated at 100 points on a 10 x 10 grid (spacing 0.3, |x|, |y| <= 1.35) with k = 50. At
    // the grid's corner the density is ~790 photons/m^2, so the k-th distance is ~0.14: the discs
    // do not overlap and the 100 errors are independent (to the 50/10^5 correlation of a
    // fixed photon count). Their mean relative error must be within 3.9 standard errors of the
    // derived bias (two-sided level 1e-4, a normal mean of 100), plus 0.005 for the bias the
    // curvature of E adds (Laplacian(E)/E * r^2/8 for the box, where Laplacian(E)/E =
    // (9 rho^2 - 6 h^2) / (h^2 + rho^2)^2 is -6 at the centre (r^2 = 0.002) and at most 1.35
    // elsewhere (r^2 <= 0.02): at most 0.0035 at any grid point for the box, half that for
    // Simpson, whose second moment is r^2/4 instead of r^2/2); their sample variance
    // over the derived one is a chi-square / 99 that must not fall in either 5e-5 tail. The same
    // criterion rejects a reference without the cosine (its mean error is about -0.31).
    const std::uint64_t seed = 42;
    const double h = 1.0, phi = 4 * pi, intensity = phi / (4 * pi);
    const photon::photon_map map(point_light_deposits(100'000, seed, h, phi));
    INFO("seed " << seed << ", " << map.size() << " deposits");
    const double k = 50;
    const auto check = [&](auto filter, const char* name) {
        INFO(name);
        photon::radiance_estimator est({.k = 50}, filter);
        const auto [bias, sigma] = expected_bias_and_sigma(filter, k);
        double sum = 0, sum2 = 0, sum_wrong = 0;
        const int m = 100;
        for (int i = 0; i < 10; ++i)
            for (int j = 0; j < 10; ++j) {
                const double x = -1.35 + 0.3 * i, y = -1.35 + 0.3 * j;
                const double e = est.irradiance(map, {x, y, 0}, {0, 0, 1}).x;
                REQUIRE(est.last_count() == 50);
                const double rel = e / irradiance(intensity, h, x, y) - 1;
                sum += rel;
                sum2 += rel * rel;
                sum_wrong += e / (intensity / (x * x + y * y + h * h)) - 1; // I / d^2: no cosine
            }
        const double mean = sum / m, variance = (sum2 - m * mean * mean) / (m - 1);
        const double tolerance = 3.9 * sigma / std::sqrt(double(m)) + 0.005;
        INFO("mean relative error " << mean << ", expected bias " << bias << ", tolerance " << tolerance);
        INFO("relative standard deviation " << std::sqrt(variance) << ", expected " << sigma);
        CHECK(std::abs(mean - bias) <= tolerance);
        const double p_high = photon::stats::chi_square_survival((m - 1) * variance / (sigma * sigma), m - 1);
        CHECK(p_high > 5e-5);
        CHECK(p_high < 1 - 5e-5);
        CHECK(std::abs(sum_wrong / m - bias) > tolerance); // companion: the wrong law is rejected
    };
    check(photon::box_filter{}, "box");
    check(photon::cone_filter{1.1}, "cone k = 1.1");
    check(photon::simpson_filter{}, "simpson");
}

TEST_CASE("an estimate uses only the deposits on w_o's side", "[map][estimate]") {
    // The light above the plane and another one below it: from above, the mixed map gives what the
    // map of the upper light alone gives (the k nearest of the upper side, not k of both), and
    // from below only the lower light's; a map lit from above alone is dark from below.
    const auto above = point_light_deposits(20'000, 1, 1.0, 4 * pi, +1.0);
    auto both = above;
    const auto below = point_light_deposits(20'000, 2, 0.5, 4 * pi, -1.0);
    both.insert(both.end(), below.begin(), below.end());
    const photon::photon_map upper(above), lower(below), mixed(both);
    photon::radiance_estimator est({.k = 40});
    for (const double x : {-0.5, 0.0, 0.3}) {
        const dvec3 p{x, 0.1, 0};
        const double from_above = est.irradiance(mixed, p, {0, 0, 1}).x;
        CHECK(from_above == Approx(est.irradiance(upper, p, {0, 0, 1}).x).epsilon(1e-12));
        CHECK(est.irradiance(mixed, p, {0, 0, -1}).x == Approx(est.irradiance(lower, p, {0, 0, -1}).x).epsilon(1e-12));
        CHECK(est.irradiance(upper, p, {0, 0, -1}).x == 0.0);
        CHECK(est.last_count() == 0);
        // The side is read from w_o's sign along each deposit's normal, not from its length.
        CHECK(est.irradiance(mixed, p, {0.3, 0, 0.01}).x == Approx(from_above).epsilon(1e-12));
    }
}

TEST_CASE("radiance hands f the direction toward the light and w_o", "[map][estimate]") {
    const photon::photon_map map(point_light_deposits(50'000, 3, 1.0, 4 * pi));
    photon::radiance_estimator est({.k = 60});
    const dvec3 w_o = glm::normalize(dvec3(0.2, -0.1, 1.0));
    for (const double x : {0.0, 0.6, 1.2}) {
        const dvec3 p{x, -0.3, 0};
        const dvec3 e = est.irradiance(map, p, w_o);
        // Lambert: f = rho / pi, so L = rho E / pi.
        const dvec3 rho{0.2, 0.5, 0.8};
        const dvec3 lambert = est.radiance(map, p, w_o, [&](const dvec3&, const dvec3&) { return rho / pi; });
        for (int c = 0; c < 3; ++c) CHECK(lambert[c] == Approx(rho[c] / pi * e[c]).epsilon(1e-12));
        // f = w_i . z: w_i must point back toward the light (within the disc's spread, ~0.1 rad),
        // so L / E is the cosine there; the photon's travel direction would give 0.
        const double cos_theta = 1.0 / std::sqrt(1.0 + x * x + 0.09);
        const dvec3 l = est.radiance(map, p, w_o, [](const dvec3& w_i, const dvec3&) { return dvec3(std::max(0.0, w_i.z)); });
        CHECK(l.x / e.x == Approx(cos_theta).epsilon(0.01));
        // f sees the w_o it was given.
        const dvec3 seen = est.radiance(map, p, w_o, [&](const dvec3&, const dvec3& w) { return dvec3(w == w_o ? 1.0 : 0.0); });
        CHECK(seen.x == Approx(e.x).epsilon(1e-12));
    }
}

TEST_CASE("fewer than k deposits: r = r_max, none gives 0, never NaN", "[map][estimate]") {
    std::vector<photon::deposit> few;
    for (const double x : {0.1, -0.2, 0.05}) {
        photon::deposit d;
        d.position = {x, 0, 0};
        d.power = {1.0f, 2.0f, 3.0f};
        few.push_back(d); // arrived going -z onto a +z normal: lit from above
    }
    const photon::photon_map map(few);
    photon::radiance_estimator capped({.k = 50, .max_radius = 0.5});
    const dvec3 e = capped.irradiance(map, {0, 0, 0}, {0, 0, 1});
    CHECK(capped.last_count() == 3);
    CHECK(capped.last_radius() == 0.5);
    CHECK(e.x == Approx(3.0 / (pi * 0.25)).epsilon(1e-14));
    CHECK(e.z == Approx(9.0 / (pi * 0.25)).epsilon(1e-14));
    CHECK(capped.irradiance(map, {5, 0, 0}, {0, 0, 1}) == dvec3(0.0)); // none within r_max
    CHECK(capped.irradiance(photon::photon_map{}, {0, 0, 0}, {0, 0, 1}) == dvec3(0.0)); // empty map

    photon::radiance_estimator uncapped({.k = 50});
    const dvec3 u = uncapped.irradiance(map, {0, 0, 0}, {0, 0, 1});
    CHECK(uncapped.last_radius() == Approx(0.2).epsilon(1e-15)); // the farthest of the whole map
    CHECK(u.x == Approx(3.0 / (pi * 0.04)).epsilon(1e-12));

    // Every deposit used exactly at x, no cap: no disc, 0 rather than infinity; with a cap, r_max.
    const photon::photon_map piled(std::vector<photon::deposit>(10, few[0]));
    photon::radiance_estimator two({.k = 2});
    CHECK(two.irradiance(piled, few[0].position, {0, 0, 1}) == dvec3(0.0));
    photon::radiance_estimator two_capped({.k = 2, .max_radius = 0.1});
    CHECK(two_capped.irradiance(piled, few[0].position, {0, 0, 1}).x == Approx(2.0 / (pi * 0.01)).epsilon(1e-14));
}
