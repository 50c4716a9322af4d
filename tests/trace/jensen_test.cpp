// The Jensen pass against closed forms: power conservation in a closed diffuse sphere (every
// photon ends absorbed, so the deposits over all bounces add up to Phi / (1 - a), Phi a / (1 - a)
// without the direct ones), the same with a glass and a mirror ball inside (global photons now
// transmit), the caustic map against the caustic part of the global map, the deposits' fields, and
// the same bits on any thread count.
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>
#include <photon/stats/distributions.hpp>
#include <photon/trace/jensen.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using photon::dvec3;
using photon::photon_kind;
using scene_t = photon::scene<photon::sphere, photon::plane>;

namespace {

photon::material make(std::string name, dvec3 kd, dvec3 ks, double alpha = 0.0, double ior = 1.0) {
    photon::material m;
    m.name = std::move(name);
    m.diffuse = kd;
    m.specular = ks;
    m.alpha = alpha;
    m.ior = ior;
    return m;
}

/// The closed diffuse sphere of radius 1 about the origin, albedo a, a light of power phi at its
/// centre; optionally a clear glass ball and a white mirror ball inside (albedo 1: they only
/// redirect, so the number of diffuse hits of a photon is still geometric with mean 1 / (1 - a)).
scene_t closed_sphere(dvec3 a, dvec3 phi, bool with_balls) {
    scene_t s;
    s.add(photon::sphere{{0, 0, 0}, 1.0}, s.add_material(make("wall", a, dvec3(0.0))), "room", "sphere");
    if (with_balls) {
        s.add(photon::sphere{{0.4, 0, 0}, 0.3}, s.add_material(make("glass", dvec3(0.0), dvec3(0.0), 1.0, 1.5)),
              "glass", "sphere");
        s.add(photon::sphere{{-0.4, 0.2, 0}, 0.25}, s.add_material(make("mirror", dvec3(0.0), dvec3(1.0))),
              "mirror", "sphere");
    }
    s.add_light({"lamp", {0, 0, 0}, phi});
    return s;
}

/// The two-sided normal quantile z with 2 P(Z > z) = level (bisection).
double two_sided_z(double level) {
    double lo = 0.0, hi = 40.0;
    while (hi - lo > 1e-12) {
        const double z = (lo + hi) / 2.0;
        (2.0 * photon::stats::normal_survival(z) > level ? lo : hi) = z;
    }
    return (lo + hi) / 2.0;
}

/// Mean and standard error over photons of each photon's total deposited power (all deposits, and
/// all but the photon's first), from `count` photons traced as the pass traces them.
struct per_photon {
    dvec3 mean_all{0.0}, se_all{0.0}, mean_indirect{0.0}, se_indirect{0.0};
    std::uint64_t escaped = 0, bounce_limit = 0, transmitted_paths = 0;
};

template <class Tracer>
per_photon trace_photons(const Tracer& tracer, photon_kind map, int count) {
    per_photon out;
    dvec3 s_all(0.0), s2_all(0.0), s_ind(0.0), s2_ind(0.0);
    for (int i = 0; i < count; ++i) {
        dvec3 all(0.0), indirect(0.0);
        bool through_glass = false, first = true;
        const auto end = tracer.trace(map, 0, std::uint64_t(i), [&](const photon::deposit& d) {
            all += dvec3(d.power);
            // Past the photon's first deposit (with balls inside, the first may follow a
            // refraction or a mirror event: bounces > 0 but still the first diffuse hit).
            if (!first) indirect += dvec3(d.power);
            first = false;
            through_glass = through_glass || d.caustic();
        });
        out.escaped += end == photon::path_end::escaped;
        out.bounce_limit += end == photon::path_end::bounce_limit;
        out.transmitted_paths += through_glass;
        s_all += all, s2_all += all * all, s_ind += indirect, s2_ind += indirect * indirect;
    }
    const double n = count;
    out.mean_all = s_all / n;
    out.se_all = glm::sqrt(glm::max(s2_all / n - out.mean_all * out.mean_all, dvec3(0.0)) / n);
    out.mean_indirect = s_ind / n;
    out.se_indirect = glm::sqrt(glm::max(s2_ind / n - out.mean_indirect * out.mean_indirect, dvec3(0.0)) / n);
    return out;
}

} // namespace

TEST_CASE("power is conserved in a closed diffuse sphere: deposits add up to Phi / (1 - a)", "[jensen][conservation]") {
    // 20,000 photons a case, max_bounce 2000 (the truncation a^2000 is far below any SE). Each
    // channel's mean total per photon against Phi / (1 - a) (all deposits) and Phi a / (1 - a)
    // (without each photon's first deposit: the direct one, or with the balls the first diffuse hit), within z standard errors computed from the run; family level
    // 0.1% over 4 cases x 3 channels x 2 sums, Sidak-split. The albedos keep a^2 / P(survive) < 1,
    // so the per-photon totals have finite variance and the SE means what it says.
    struct scenario { const char* name; dvec3 albedo; dvec3 phi; bool balls; };
    const std::vector<scenario> cases{{"gray 0.5", dvec3(0.5), dvec3(1.0), false},
                                      {"coloured (0.4, 0.5, 0.6)", {0.4, 0.5, 0.6}, {2.0, 1.0, 0.5}, false},
                                      {"gray 0.9", dvec3(0.9), dvec3(1.0), false},
                                      {"gray 0.5 with a glass and a mirror ball", dvec3(0.5), dvec3(1.0), true}};
    const double z = two_sided_z(photon::stats::sidak_alpha(0.001, cases.size() * 3 * 2));
    std::uint64_t seed = 11; // a seed a case, so that no two cases share their roulette draws
    for (const scenario& c : cases) {
        const scene_t s = closed_sphere(c.albedo, c.phi, c.balls);
        const photon::jensen_tracer tracer(s, {.seed = seed, .max_bounce = 2000});
        const per_photon r = trace_photons(tracer, photon_kind::global, 20000);
        INFO(c.name << ", seed " << seed << ", 20000 photons, z " << z);
        ++seed;
        CHECK(r.escaped == 0);
        CHECK(r.bounce_limit == 0);
        if (c.balls) CHECK(r.transmitted_paths > 0);
        for (int k = 0; k < 3; ++k) {
            const double all = c.phi[k] / (1 - c.albedo[k]), indirect = c.phi[k] * c.albedo[k] / (1 - c.albedo[k]);
            INFO("channel " << k << ": all " << r.mean_all[k] << " +- " << r.se_all[k] << " (expected " << all
                            << "); indirect " << r.mean_indirect[k] << " +- " << r.se_indirect[k] << " (expected "
                            << indirect << ")");
            CHECK(std::fabs(r.mean_all[k] - all) <= z * r.se_all[k]);
            CHECK(std::fabs(r.mean_indirect[k] - indirect) <= z * r.se_indirect[k]);
        }
    }
}

TEST_CASE("companion: conservation rejects a BSDF whose diffuse weight forgets the roulette", "[jensen][conservation][companion]") {
    // A Lambert lobe weighted rho_d instead of rho_d / P(diffuse) (the roulette's survival
    // probability left out) deposits Phi / (1 - a^2) = 1.333 instead of 2 at a = 0.5: the same
    // z-test must reject it.
    struct forgetful : photon::course_bsdf {
        [[nodiscard]] std::optional<photon::bsdf_sample> sample(const photon::material& m, const dvec3& wo,
                                                                const dvec3& n, double u, glm::dvec2 u2,
                                                                photon::transport_mode mode) const noexcept {
            auto s = course_bsdf::sample(m, wo, n, u, u2, mode);
            if (s && s->lobe == photon::bsdf_lobe::diffuse) s->weight = m.diffuse;
            return s;
        }
    };
    const scene_t s = closed_sphere(dvec3(0.5), dvec3(1.0), false);
    const photon::jensen_tracer<scene_t, forgetful> tracer(s, {.seed = 11, .max_bounce = 2000});
    const per_photon r = trace_photons(tracer, photon_kind::global, 20000);
    const double z = two_sided_z(photon::stats::sidak_alpha(0.001, 4 * 3 * 2));
    INFO("mean " << r.mean_all.x << " +- " << r.se_all.x);
    CHECK(std::fabs(r.mean_all.x - 2.0) > z * r.se_all.x);
}

TEST_CASE("the pass's global map holds what its photons deposit, divided by the photons emitted", "[jensen][pass]") {
    // The pass traces the same keyed photons as trace() and takes the first 30,000 deposits by
    // photon index: its total power is their sum over the photons emitted (float deposits: 1e-5
    // relative), so the conservation above holds for the map itself (the last photon's deposits past
    // the 30,000th are dropped: a bias of one path in 15,000); and it is the same bits on 1 and 2
    // threads.
    const scene_t s = closed_sphere({0.4, 0.5, 0.6}, {2.0, 1.0, 0.5}, true);
    const photon::jensen_tracer one(s, {.seed = 3, .max_bounce = 2000, .threads = 1});
    const photon::jensen_tracer two(s, {.seed = 3, .max_bounce = 2000, .threads = 2});
    const auto a = one.shoot_global(30000);
    const auto b = two.shoot_global(30000);
    REQUIRE(a.deposits.size() == 30000);
    CHECK(a.deposits == b.deposits);
    CHECK(a.stats.emitted == b.stats.emitted);
    CHECK(a.stats.absorbed == a.stats.emitted); // closed: every photon ends absorbed
    dvec3 total(0.0);
    for (const auto& d : a.deposits) total += dvec3(d.power);
    // The first 30,000 deposits by photon index, traced one photon at a time.
    dvec3 first(0.0);
    std::size_t taken = 0;
    for (std::uint64_t i = 0; i < a.stats.emitted; ++i)
        (void)one.trace(photon_kind::global, 0, i, [&](const photon::deposit& d) {
            if (taken++ < 30000) first += dvec3(d.power);
        });
    CHECK(taken >= 30000);
    const per_photon r = trace_photons(one, photon_kind::global, int(a.stats.emitted));
    INFO("emitted " << a.stats.emitted << ", map total " << total.x << " " << total.y << " " << total.z);
    for (int k = 0; k < 3; ++k) CHECK(total[k] == Approx(first[k] / double(a.stats.emitted)).epsilon(1e-5));
    // And it is Phi / (1 - a) within its SE (0.1%).
    const dvec3 expected{2.0 / 0.6, 1.0 / 0.5, 0.5 / 0.4};
    for (int k = 0; k < 3; ++k) CHECK(std::fabs(total[k] - expected[k]) <= 3.29 * r.se_all[k]);
}

TEST_CASE("the caustic map is the global map's L S+ D part", "[jensen][caustic]") {
    // A glass ball over a gray floor, a light above. Every caustic deposit came through specular
    // events only; the caustic pass's total power per photon equals that of the global pass's
    // caustic deposits (two independent samples: |m1 - m2| <= 3.29 sqrt(se1^2 + se2^2), 0.1%).
    scene_t s;
    s.add(photon::sphere{{0, 1.5, 0}, 1.0}, s.add_material(make("glass", dvec3(0.0), dvec3(0.1), 0.9, 1.5)),
          "ball", "sphere");
    s.add(photon::plane::through({0, 0, 0}, {0, 1, 0}), s.add_material(make("gray", dvec3(0.5), dvec3(0.0))),
          "floor", "plane");
    s.add_light({"lamp", {0, 4, 0}, {1, 1, 1}});
    const photon::jensen_tracer tracer(s, {.seed = 5});
    const auto caustic = tracer.shoot_caustic(5000);
    REQUIRE(caustic.deposits.size() == 5000);
    for (const auto& d : caustic.deposits) {
        REQUIRE(d.caustic());
        REQUIRE(d.surface == 1u);
        REQUIRE(d.position.y == Approx(0.0).margin(1e-12));
        REQUIRE(d.direction.y < 0.0f); // arrived from above, into the floor
    }
    const int photons = 40000;
    dvec3 m[2]{}, m2[2]{};
    for (int which = 0; which < 2; ++which) {
        const photon_kind map = which == 0 ? photon_kind::caustic : photon_kind::global;
        for (int i = 0; i < photons; ++i) {
            double sum = 0.0;
            (void)tracer.trace(map, 0, std::uint64_t(i), [&](const photon::deposit& d) {
                if (d.caustic()) sum += d.power.x;
            });
            m[which].x += sum, m2[which].x += sum * sum;
        }
    }
    const double mc = m[0].x / photons, mg = m[1].x / photons;
    const double vc = (m2[0].x / photons - mc * mc) / photons, vg = (m2[1].x / photons - mg * mg) / photons;
    INFO("caustic pass " << mc << ", global pass's caustic part " << mg << ", seed 5");
    CHECK(mc > 0.0);
    CHECK(std::fabs(mc - mg) <= 3.29 * std::sqrt(vc + vg));
}

TEST_CASE("a direct deposit records where, whence, what and how", "[jensen][deposit]") {
    // A light over an infinite gray floor: every photon going down deposits once at bounce 0.
    scene_t s;
    s.add(photon::plane::through({0, 0, 0}, {0, 1, 0}), s.add_material(make("gray", dvec3(0.5), dvec3(0.0))),
          "floor", "plane");
    s.add_light({"lamp", {0, 2, 0}, {4, 4, 4}});
    const photon::jensen_tracer tracer(s, {.seed = 9});
    const auto global = tracer.shoot_global(2000);
    REQUIRE(global.deposits.size() == 2000);
    for (const auto& d : global.deposits) {
        REQUIRE(d.position.y == Approx(0.0).margin(1e-12));
        REQUIRE(d.normal == glm::vec3(0, 1, 0));
        // The direction it arrived in points from the light to the point.
        const dvec3 from_light = glm::normalize(d.position - dvec3(0, 2, 0));
        REQUIRE(glm::length(dvec3(d.direction) - from_light) < 1e-6);
        REQUIRE(d.direct());
        REQUIRE(d.specular_path);
        REQUIRE(d.power.x == Approx(4.0 / double(global.stats.emitted)).epsilon(1e-6));
    }
    // Half the photons go up and escape; the ones that reach the floor bounce up and escape too.
    CHECK(global.stats.escaped == global.stats.emitted - global.stats.absorbed);
}

TEST_CASE("a pass that cannot fill its map says so and stops", "[jensen][give-up]") {
    // Only a diffuse floor: nothing specular, so the caustic map is skipped with a note. A light
    // with nothing around it: every photon escapes, and the global pass gives up after
    // give_up_after photons with no deposit, with a note, instead of looping forever.
    scene_t s;
    s.add(photon::plane::through({0, 0, 0}, {0, 1, 0}), s.add_material(make("gray", dvec3(0.5), dvec3(0.0))),
          "floor", "plane");
    s.add_light({"lamp", {0, 2, 0}, {1, 1, 1}});
    const photon::jensen_tracer tracer(s, {.seed = 2});
    const auto caustic = tracer.shoot_caustic(100);
    CHECK(caustic.stats.skipped);
    CHECK(caustic.deposits.empty());
    CHECK_THAT(caustic.stats.note, Catch::Contains("caustic map is empty"));

    scene_t empty;
    empty.add(photon::sphere{{0, 0, -10}, 1.0}, empty.add_material(make("glass", dvec3(0.0), dvec3(0.0), 1.0, 1.5)),
              "far", "sphere");
    empty.add_light({"lamp", {0, 0, 10}, {1, 1, 1}});
    const photon::jensen_tracer lonely(empty, {.seed = 2, .threads = 2, .give_up_after = 5000});
    const auto global = lonely.shoot_global(100);
    CHECK(global.deposits.empty());
    CHECK(global.stats.gave_up);
    CHECK(global.stats.emitted == 5000);
    CHECK(global.stats.escaped == 5000);
    CHECK_THAT(global.stats.note, Catch::Contains("emission stopped"));
}
