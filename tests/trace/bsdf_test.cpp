// course_bsdf against oracles: Fresnel's closed forms (the sine and tangent laws, a different
// formula from the cosine form the code uses), Snell's law, reciprocity, the lobe probabilities and
// albedo by chi-square and z-tests (with companions that show a wrong model is rejected), the
// cosine lobe by chi-square over equal-probability cells, and a white furnace.
#include <photon/random/pcg32.hpp>
#include <photon/stats/distributions.hpp>
#include <photon/trace/bsdf.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using photon::bsdf_lobe;
using photon::course_bsdf;
using photon::dvec3;
using photon::material;
using photon::transport_mode;

namespace {

constexpr double deg = std::numbers::pi / 180.0;

material make(std::string name, dvec3 kd, dvec3 ks, double alpha = 0.0, double ior = 1.0) {
    material m;
    m.name = std::move(name);
    m.diffuse = kd;
    m.specular = ks;
    m.alpha = alpha;
    m.ior = ior;
    return m;
}

/// Unit direction at angle theta from +z, in the xz plane (x >= 0): away from the surface z = 0.
dvec3 at_angle(double theta) { return {std::sin(theta), 0.0, std::cos(theta)}; }

/// Fresnel reflectance by the sine and tangent laws (Born and Wolf 1.5.3): theta_i in the medium of
/// index n1, refracted into n2. R_s = sin^2(ti - tt) / sin^2(ti + tt), R_p = tan^2(ti - tt) /
/// tan^2(ti + tt), R = (R_s + R_p) / 2; at normal incidence the limit ((n1 - n2) / (n1 + n2))^2;
/// past the critical angle 1.
double fresnel_closed_form(double theta_i, double n1, double n2) {
    if (theta_i == 0.0) return std::pow((n1 - n2) / (n1 + n2), 2);
    const double s = n1 / n2 * std::sin(theta_i);
    if (s >= 1.0) return 1.0;
    const double theta_t = std::asin(s);
    const double rs = std::pow(std::sin(theta_i - theta_t) / std::sin(theta_i + theta_t), 2);
    const double rp = std::pow(std::tan(theta_i - theta_t) / std::tan(theta_i + theta_t), 2);
    return (rs + rp) / 2.0;
}

/// Pearson's chi-square p-value of counts against probabilities (cells of probability 0 must be
/// empty: otherwise p = 0; cells expecting under 5 are pooled into one).
double chi_square_p(const std::vector<double>& observed, const std::vector<double>& probability) {
    double total = 0.0;
    for (double o : observed) total += o;
    double statistic = 0.0, pool_o = 0.0, pool_e = 0.0;
    int cells = 0;
    for (std::size_t i = 0; i < observed.size(); ++i) {
        const double e = probability[i] * total;
        if (e <= 0.0) {
            if (observed[i] > 0.0) return 0.0;
            continue;
        }
        if (e < 5.0) {
            pool_o += observed[i];
            pool_e += e;
            continue;
        }
        statistic += (observed[i] - e) * (observed[i] - e) / e;
        ++cells;
    }
    if (pool_e > 0.0) {
        statistic += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
        ++cells;
    }
    if (cells < 2) return 1.0; // one outcome only: nothing to test
    return photon::stats::chi_square_survival(statistic, cells - 1);
}

/// Outcome counts of n samples of m from wo (cells: diffuse, mirror, reflection, transmission,
/// absorbed) and the mean weight of a sample (absorption weighs 0) with its standard error.
struct sampled {
    std::vector<double> counts = std::vector<double>(5, 0.0);
    dvec3 mean{0.0};
    dvec3 standard_error{0.0};
};

sampled sample_many(const course_bsdf& bsdf, const material& m, const dvec3& wo, const dvec3& n,
                    std::uint64_t seed, int count, transport_mode mode = transport_mode::importance) {
    photon::pcg32 rng(seed);
    sampled out;
    dvec3 sum(0.0), sum2(0.0);
    for (int i = 0; i < count; ++i) {
        const double u = rng.uniform();
        const glm::dvec2 u2{rng.uniform(), rng.uniform()};
        const auto s = bsdf.sample(m, wo, n, u, u2, mode);
        if (!s) {
            out.counts[4] += 1;
            continue;
        }
        out.counts[static_cast<std::size_t>(s->lobe)] += 1;
        sum += s->weight;
        sum2 += s->weight * s->weight;
    }
    out.mean = sum / double(count);
    out.standard_error = glm::sqrt(glm::max(sum2 / double(count) - out.mean * out.mean, dvec3(0.0)) / double(count));
    return out;
}

/// The lobe probabilities the rendering notes prescribe, computed here from the material's numbers
/// (weight means, scaled to 1 when over) and Fresnel's closed form: the oracle for the sampler.
std::vector<double> prescribed(const material& m, double theta_o, bool from_outside) {
    const auto mean = [](dvec3 c) { return (c.x + c.y + c.z) / 3.0; };
    double d = (1 - m.alpha) * mean(m.diffuse), s = (1 - m.alpha) * mean(m.specular), t = m.alpha;
    const double total = d + s + t;
    if (total > 1.0) d /= total, s /= total, t /= total;
    const double f = from_outside ? fresnel_closed_form(theta_o, 1.0, m.ior) : fresnel_closed_form(theta_o, m.ior, 1.0);
    return {d, s, t * f, t * (1 - f), std::max(0.0, 1.0 - (d + s + t))};
}

const std::vector<material>& test_materials() {
    static const std::vector<material> all{
        make("airball red", dvec3(0.7), dvec3(0.3)),
        make("airball blue", dvec3(0.2), dvec3(0.8)),
        make("airball cyan", dvec3(0.2), dvec3(0.8), 0.4, 1.000293),
        make("room glass", dvec3(0.0), dvec3(0.1), 0.9, 1.5),
        make("coloured wall", {0.7, 0.2, 0.2}, dvec3(0.0)),
        make("coloured mix", {0.1, 0.4, 0.6}, {0.3, 0.2, 0.05}, 0.3, 1.33),
        make("dense glass", dvec3(0.05), dvec3(0.0), 0.8, 2.4),
        make("too bright", {0.9, 0.5, 0.5}, {0.4, 0.3, 0.2}),
    };
    return all;
}

} // namespace

TEST_CASE("the dielectric's Fresnel reflectance matches the sine and tangent laws", "[bsdf][fresnel]") {
    // Entering glass (1 -> 1.5) at 0, 45 and 80 degrees; leaving it (1.5 -> 1) at 0, 30 and just
    // below the critical angle asin(1 / 1.5) = 41.81 degrees. The BSDF reflects exactly when its
    // lobe uniform falls under F, so a uniform just below F must reflect and one just above refract.
    const course_bsdf bsdf;
    const material glass = make("glass", dvec3(0.0), dvec3(0.0), 1.0, 1.5);
    const dvec3 n{0, 0, 1};
    const double critical = std::asin(1.0 / 1.5);
    struct row { double theta; bool outside; };
    for (const row r : {row{0.0, true}, row{45 * deg, true}, row{80 * deg, true}, row{0.0, false},
                        row{30 * deg, false}, row{critical - 1e-6, false}}) {
        const double f = r.outside ? fresnel_closed_form(r.theta, 1.0, 1.5) : fresnel_closed_form(r.theta, 1.5, 1.0);
        INFO("theta " << r.theta / deg << " deg, from " << (r.outside ? "outside" : "inside") << ", F = " << f);
        const double cos_i = std::cos(r.theta);
        CHECK(photon::fresnel_dielectric(cos_i, r.outside ? 1.0 / 1.5 : 1.5) == Approx(f).epsilon(1e-9));
        const dvec3 wo = r.outside ? at_angle(r.theta) : -at_angle(r.theta);
        const auto below = bsdf.sample(glass, wo, n, f * (1 - 1e-9), {0.5, 0.5}, transport_mode::importance);
        const auto above = bsdf.sample(glass, wo, n, f * (1 + 1e-9) + 1e-15, {0.5, 0.5}, transport_mode::importance);
        REQUIRE(below);
        REQUIRE(above);
        CHECK(below->lobe == bsdf_lobe::reflection);
        CHECK(above->lobe == bsdf_lobe::transmission);
        CHECK(below->pdf == Approx(f).epsilon(1e-9));
        CHECK(above->pdf == Approx(1 - f).epsilon(1e-9));
    }
    // Normal incidence on glass: ((1.5 - 1) / (1.5 + 1))^2 = 0.04 from either side.
    CHECK(fresnel_closed_form(0.0, 1.0, 1.5) == Approx(0.04).epsilon(1e-15));
    CHECK(photon::fresnel_dielectric(1.0, 1.0 / 1.5) == Approx(0.04).epsilon(1e-12));
    CHECK(photon::fresnel_dielectric(1.0, 1.5) == Approx(0.04).epsilon(1e-12));
    // F rises to 1 at the critical angle (R_s and R_p both tend to 1) ...
    CHECK(photon::fresnel_dielectric(std::cos(critical - 1e-9), 1.5) > 0.999);
    // ... and past it every event is a total internal reflection, whatever the uniform.
    for (double theta : {critical + 1e-9, 50 * deg, 89 * deg}) {
        INFO("theta " << theta / deg);
        for (double u : {0.0, 0.5, 0.999999}) {
            const auto s = bsdf.sample(glass, -at_angle(theta), n, u, {0.5, 0.5}, transport_mode::importance);
            REQUIRE(s);
            CHECK(s->lobe == bsdf_lobe::reflection);
            CHECK(s->weight == dvec3(1.0));
            CHECK(s->wi.z < 0.0); // stays inside
        }
    }
}

TEST_CASE("refraction obeys Snell's law and radiance is scaled by (eta_i / eta_t)^2", "[bsdf][snell]") {
    const course_bsdf bsdf;
    const material glass = make("glass", dvec3(0.0), dvec3(0.0), 1.0, 1.5);
    const dvec3 n{0, 0, 1};
    for (double theta : {0.0, 10 * deg, 45 * deg, 80 * deg}) {
        for (bool outside : {true, false}) {
            INFO("theta " << theta / deg << " from " << (outside ? "outside" : "inside"));
            const double eta_i = outside ? 1.0 : 1.5, eta_t = outside ? 1.5 : 1.0;
            if (eta_i / eta_t * std::sin(theta) >= 1.0) continue; // TIR: tested above
            const dvec3 wo = outside ? at_angle(theta) : -at_angle(theta);
            const auto imp = bsdf.sample(glass, wo, n, 0.999999, {0.5, 0.5}, transport_mode::importance);
            const auto rad = bsdf.sample(glass, wo, n, 0.999999, {0.5, 0.5}, transport_mode::radiance);
            REQUIRE(imp);
            REQUIRE(rad);
            REQUIRE(imp->lobe == bsdf_lobe::transmission);
            // Snell: eta_i sin(theta_i) = eta_t sin(theta_t); the ray crosses to the other side,
            // in the plane of incidence, on the far side of the normal from wo.
            const double sin_t = std::hypot(imp->wi.x, imp->wi.y);
            CHECK(eta_t * sin_t == Approx(eta_i * std::sin(theta)).margin(1e-12));
            CHECK(imp->wi.z * wo.z < 0.0);
            CHECK(imp->wi.y == Approx(0.0).margin(1e-15));
            CHECK(imp->wi.x * wo.x <= 0.0);
            CHECK(glm::length(imp->wi) == Approx(1.0).epsilon(1e-14));
            CHECK(imp->weight == dvec3(1.0)); // power crosses unscaled
            CHECK(rad->weight.x == Approx(std::pow(eta_i / eta_t, 2)).epsilon(1e-14));
        }
    }
}

TEST_CASE("the BSDF is reciprocal", "[bsdf][reciprocity]") {
    // The diffuse part: f(wo, wi) = f(wi, wo) for random pairs on both sides. The delta lobes:
    // what the mirror and the dielectric send from wo to wi they send from wi back to wo, with the
    // same probability (F from both sides of a refraction is the same: Stokes' relations); the
    // radiance weights of the two ways multiply to 1 (f_t / eta_t^2 is symmetric, Veach 1997, 5.2).
    const course_bsdf bsdf;
    const dvec3 n = glm::normalize(dvec3(0.3, -0.2, 0.9));
    photon::pcg32 rng(20261216);
    INFO("seed 20261216");
    for (const material& m : test_materials()) {
        INFO(m.name);
        for (int i = 0; i < 2000; ++i) {
            const dvec3 wo = photon::uniform_sphere(rng), wi = photon::uniform_sphere(rng);
            const dvec3 a = bsdf.f(m, wo, wi, n), b = bsdf.f(m, wi, wo, n);
            REQUIRE(a == b);
            if (glm::dot(wo, n) * glm::dot(wi, n) > 0.0) REQUIRE(a.x >= 0.0);
            else REQUIRE(a == dvec3(0.0));
            // A delta event and its reverse.
            const double u = rng.uniform();
            const auto s = bsdf.sample(m, wo, n, u, {rng.uniform(), rng.uniform()}, transport_mode::radiance);
            if (!s || !s->specular()) continue;
            const auto back = bsdf.sample(m, s->wi, n, u, {0.5, 0.5}, transport_mode::radiance);
            REQUIRE(back);
            REQUIRE(back->lobe == s->lobe);
            REQUIRE(glm::length(back->wi - wo) < 1e-12);
            REQUIRE(back->pdf == Approx(s->pdf).epsilon(1e-9));
            if (s->lobe == bsdf_lobe::transmission) {
                const auto imp = bsdf.sample(m, wo, n, u, {0.5, 0.5}, transport_mode::importance);
                REQUIRE((s->weight.x * back->weight.x) == Approx(imp->weight.x * imp->weight.x).epsilon(1e-12));
            }
        }
    }
}

TEST_CASE("each lobe is chosen as often as the notes prescribe, and the albedo is the weights' sum",
          "[bsdf][energy]") {
    // Per material and per incidence (outside at 0, 45 and 80 degrees, inside at 30 and 60: past
    // glass's critical angle), 20,000 samples: Pearson's chi-square of the five outcomes (diffuse,
    // mirror, reflection, transmission, absorbed) against the prescribed probabilities, and a
    // z-test of the mean weight in each channel against the albedo (1 - alpha)(rho_d + rho_s) +
    // alpha (when the lobe weights add up to at most 1). Family level 1% for each kind, Sidak-split.
    const course_bsdf bsdf;
    const dvec3 n{0, 0, 1};
    struct incidence { double theta; bool outside; };
    const std::array<incidence, 5> angles{{{0.0, true}, {45 * deg, true}, {80 * deg, true}, {30 * deg, false}, {60 * deg, false}}};
    const std::size_t tests = test_materials().size() * angles.size();
    const double level = photon::stats::sidak_alpha(0.01, tests);
    // Two-sided normal quantile of the per-channel level (Sidak over 3 channels as well).
    const double channel_level = photon::stats::sidak_alpha(0.01, tests * 3);
    double z_crit = 0.0;
    for (double lo = 0.0, hi = 10.0; hi - lo > 1e-10;) { // bisection on 2 P(Z > z) = level
        z_crit = (lo + hi) / 2.0;
        (2.0 * photon::stats::normal_survival(z_crit) > channel_level ? lo : hi) = z_crit;
    }
    std::uint64_t seed = 7001;
    for (const material& m : test_materials()) {
        for (const incidence a : angles) {
            INFO(m.name << ", theta " << a.theta / deg << " deg from " << (a.outside ? "outside" : "inside")
                        << ", seed " << seed << ", level " << level);
            const dvec3 wo = a.outside ? at_angle(a.theta) : -at_angle(a.theta);
            const sampled s = sample_many(bsdf, m, wo, n, seed++, 20000);
            const std::vector<double> p = prescribed(m, a.theta, a.outside);
            CHECK(chi_square_p(s.counts, p) > level);
            const double albedo_scale = (1 - m.alpha) * ((m.diffuse.x + m.diffuse.y + m.diffuse.z) +
                                                         (m.specular.x + m.specular.y + m.specular.z)) / 3.0 + m.alpha;
            if (albedo_scale > 1.0) continue; // lobe probabilities rescaled: the albedo is over 1 by design
            for (int c = 0; c < 3; ++c) {
                const double albedo = (1 - m.alpha) * (m.diffuse[c] + m.specular[c]) + m.alpha;
                INFO("channel " << c << ": mean weight " << s.mean[c] << " +- " << s.standard_error[c]
                                << ", albedo " << albedo << ", z_crit " << z_crit);
                CHECK(std::fabs(s.mean[c] - albedo) <= z_crit * s.standard_error[c] + 1e-12);
            }
        }
    }
}

TEST_CASE("companion: the lobe test rejects lobes picked by the largest channel", "[bsdf][energy][companion]") {
    // A plausible wrong model (pbrt's older Russian roulette by the max component): under it the
    // coloured wall's diffuse lobe would be chosen with probability 0.7, not mean 0.367. The same
    // chi-square over the same samples must reject that model at the test's level; and the coloured
    // mix with its probabilities off by a tenth.
    const course_bsdf bsdf;
    const dvec3 n{0, 0, 1};
    const double level = photon::stats::sidak_alpha(0.01, test_materials().size() * 5);
    const material wall = make("coloured wall", {0.7, 0.2, 0.2}, dvec3(0.0));
    const sampled s = sample_many(bsdf, wall, at_angle(30 * deg), n, 4242, 20000);
    INFO("seed 4242, level " << level);
    CHECK(chi_square_p(s.counts, prescribed(wall, 30 * deg, true)) > level);
    CHECK(chi_square_p(s.counts, {0.7, 0.0, 0.0, 0.0, 0.3}) < level);
    const material mix = make("coloured mix", {0.1, 0.4, 0.6}, {0.3, 0.2, 0.05}, 0.3, 1.33);
    const sampled t = sample_many(bsdf, mix, at_angle(45 * deg), n, 4243, 20000);
    std::vector<double> off = prescribed(mix, 45 * deg, true);
    off[0] *= 0.9;
    off[4] += prescribed(mix, 45 * deg, true)[0] * 0.1;
    CHECK(chi_square_p(t.counts, prescribed(mix, 45 * deg, true)) > level);
    CHECK(chi_square_p(t.counts, off) < level);
}

TEST_CASE("the diffuse lobe is cosine-weighted on the side of wo", "[bsdf][diffuse]") {
    // 40,000 directions binned in 10 x 8 equal-probability cells of the cosine law (equal steps of
    // cos^2 theta, since P(cos theta < c) = c^2, times equal azimuth steps); chi-square at 0.1%.
    // Companion: uniform-hemisphere directions, binned the same way, are rejected. Each sample's
    // weight equals f |cos| / pdf computed from f() and pdf().
    const course_bsdf bsdf;
    const material white = make("white", dvec3(0.8), dvec3(0.0));
    const dvec3 n = glm::normalize(dvec3(-0.4, 0.8, 0.2));
    const photon::frame local = photon::frame::around(n);
    constexpr int rings = 10, sectors = 8, count = 40000;
    const auto cell = [&](const dvec3& w, const dvec3& side) {
        const double c = glm::dot(w, side);
        const double phi = std::atan2(glm::dot(w, local.b), glm::dot(w, local.t)) + std::numbers::pi;
        const int r = std::min(rings - 1, int(c * c * rings));
        const int k = std::min(sectors - 1, int(phi / (2 * std::numbers::pi) * sectors));
        return std::size_t(r * sectors + k);
    };
    const std::vector<double> uniform_cells(rings * sectors, 1.0 / (rings * sectors));
    for (double side : {1.0, -1.0}) {
        INFO("wo on the " << (side > 0 ? "normal's" : "other") << " side; seed 99");
        photon::pcg32 rng(99);
        const dvec3 wo = glm::normalize(side * n + 0.5 * local.t);
        std::vector<double> observed(rings * sectors, 0.0), wrong(rings * sectors, 0.0);
        for (int i = 0; i < count; ++i) {
            const auto s = bsdf.sample(white, wo, n, 0.0, {rng.uniform(), rng.uniform()}, transport_mode::importance);
            REQUIRE(s);
            REQUIRE(s->lobe == bsdf_lobe::diffuse);
            REQUIRE(glm::dot(s->wi, n) * side > 0.0);
            const dvec3 expected_weight = bsdf.f(white, wo, s->wi, n) * std::fabs(glm::dot(s->wi, n)) /
                                          bsdf.pdf(white, wo, s->wi, n);
            REQUIRE(glm::length(s->weight - expected_weight) < 1e-12);
            observed[cell(s->wi, side * n)] += 1;
            // Uniform on the hemisphere: cos theta uniform.
            const double c = rng.uniform(), phi = 2 * std::numbers::pi * rng.uniform(), r = std::sqrt(1 - c * c);
            wrong[cell(local.to_world({r * std::cos(phi), r * std::sin(phi), c * side}), side * n)] += 1;
        }
        CHECK(chi_square_p(observed, uniform_cells) > 1e-3);
        CHECK(chi_square_p(wrong, uniform_cells) < 1e-3);
    }
}

TEST_CASE("white furnace: with albedo 1 the mean weight of a sampled event is 1", "[bsdf][furnace]") {
    // Materials that reflect or transmit all they receive in every channel, wo uniform on the
    // sphere (both sides, grazing included): no event is absorbed and the mean weight is 1 within
    // z = 3.29 standard errors (0.1% two-sided) for photons. Camera paths on opaque ones too (for
    // the dielectric a camera path's weight is not 1: radiance changes by eta^2 across it).
    const course_bsdf bsdf;
    const dvec3 n = glm::normalize(dvec3(0.1, 0.2, -1.0));
    const std::vector<material> white{
        make("white lambert", dvec3(1.0), dvec3(0.0)),
        make("white mirror", dvec3(0.0), dvec3(1.0)),
        make("clear glass", dvec3(0.0), dvec3(0.0), 1.0, 1.5),
        make("coloured but white", {0.2, 0.5, 0.9}, {0.8, 0.5, 0.1}),
        make("half glass", {0.3, 0.6, 0.1}, {0.7, 0.4, 0.9}, 0.5, 1.33),
    };
    for (const material& m : white) {
        for (transport_mode mode : {transport_mode::importance, transport_mode::radiance}) {
            if (mode == transport_mode::radiance && m.alpha > 0.0) continue;
            INFO(m.name << (mode == transport_mode::radiance ? " (radiance)" : " (importance)") << ", seed 5150");
            photon::pcg32 rng(5150);
            dvec3 sum(0.0), sum2(0.0);
            constexpr int count = 50000;
            for (int i = 0; i < count; ++i) {
                const dvec3 wo = photon::uniform_sphere(rng);
                const auto s = bsdf.sample(m, wo, n, rng.uniform(), {rng.uniform(), rng.uniform()}, mode);
                REQUIRE(s);
                sum += s->weight;
                sum2 += s->weight * s->weight;
            }
            const dvec3 mean = sum / double(count);
            const dvec3 se = glm::sqrt(glm::max(sum2 / double(count) - mean * mean, dvec3(0.0)) / double(count));
            for (int c = 0; c < 3; ++c) {
                INFO("channel " << c << ": " << mean[c] << " +- " << se[c]);
                CHECK(std::fabs(mean[c] - 1.0) <= 3.29 * se[c] + 1e-12);
            }
        }
    }
}

TEST_CASE("materials over 1 are warned about, not rejected", "[bsdf][warnings]") {
    const std::vector<material> ms{make("airball red", dvec3(0.7), dvec3(0.3)),
                                   make("airball blue", dvec3(0.2), dvec3(0.8)),
                                   make("hot", {1.1, 0.5, 0.5}, {0.0, 0.6, 0.4})};
    const auto w = photon::energy_warnings(ms);
    REQUIRE(w.size() == 1);
    CHECK(w[0] == "material 'hot': diffuse + specular > 1 (red 1.1, green 1.1): it reflects more light than "
                  "it receives; kept as written, its lobe probabilities scaled to add up to 1");
    // Its lobes still add up to probability 1, none absorbed.
    const auto p = course_bsdf::probabilities(ms[2]);
    CHECK(p.diffuse + p.mirror + p.dielectric == Approx(1.0));
    CHECK(p.absorbed() == 0.0);
}
