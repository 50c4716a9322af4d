// Numerical stability at the extremes (issue 3, part 3): each case its own test. Tolerances are
// stated with the rounding argument that gives them; eps is the scalar's machine epsilon.
#include "support/tracer_options.hpp"

#include <photon/photon.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

namespace {
using scene_t = photon::scene<photon::sphere, photon::plane>;
constexpr double eps = std::numeric_limits<double>::epsilon();

photon::material opaque(double kd = 0, double ks = 0) {
    photon::material m;
    m.diffuse = photon::dvec3(kd);
    m.specular = photon::dvec3(ks);
    return m;
}
photon::material glass(double ior) {
    photon::material m;
    m.alpha = 0.4;
    m.ior = ior;
    m.diffuse = photon::dvec3(.2);
    m.specular = photon::dvec3(.8);
    return m;
}

template <class Storage>
void require_finite(const Storage& photons) {
    for (const auto& p : photons) {
        REQUIRE(photon::is_finite(p.position()));
        REQUIRE(photon::is_finite(p.direction()));
        REQUIRE(photon::is_finite(p.power()));
    }
}

// A unit direction making angle theta with -n (the incidence angle), in the plane of n and t.
photon::dvec3 incident(const photon::dvec3& n, const photon::dvec3& t, double theta) {
    return glm::normalize(-std::cos(theta) * n + std::sin(theta) * t);
}

template <class T>
T relative_gap(const photon::vec3<T>& a, const photon::vec3<T>& b) {
    return glm::length(a - b);
}
} // namespace

TEST_CASE("grazing incidence: refraction stays finite, unit and on the far side", "[extremes][grazing]") {
    // cos(theta_i) from 1e-300 up to 0.1, and exactly 0 (u.n = 0): entering glass (eta < 1) always
    // transmits, in both conventions; the result must be unit to rounding (normalize: a few eps)
    // and go into the surface.
    const photon::dvec3 n{0, 1, 0};
    for (double c = 1e-300; c < 0.2; c *= 10) {
        for (double cos_i : {c, 0.0, -0.0}) {
            const photon::dvec3 u = glm::normalize(photon::dvec3(std::sqrt(1 - cos_i * cos_i), -cos_i, 0));
            INFO("cos theta_i = " << cos_i);
            for (double eta : {1.0 / 1.5, 1.0 / 1.000293}) {
                const auto snell = photon::refract_snell(u, n, eta);
                const auto spec = photon::refract_spec(u, n, eta);
                REQUIRE(bool(snell));
                REQUIRE(bool(spec));
                for (const photon::dvec3& w : {*snell, *spec}) {
                    REQUIRE(photon::is_finite(w));
                    CHECK(std::fabs(glm::length(w) - 1.0) <= 4 * eps);
                    CHECK(glm::dot(w, n) < 0.0);
                }
            }
            // Leaving glass at grazing incidence is total internal reflection.
            CHECK_FALSE(photon::refract_snell(u, n, 1.5));
            CHECK_FALSE(photon::refract_spec(u, n, 1.5));
        }
    }
    // Rays tangent to a sphere: hit or not, a hit is finite and on the sphere.
    const photon::sphere s{{0, 0, 0}, 1};
    for (double offset = -1e-6; offset <= 1e-6; offset += 1e-8) {
        const photon::ray_t r({-10, 1 + offset, 0}, {1, 0, 0});
        if (auto h = s.intersect(r, 0, std::numeric_limits<double>::infinity())) {
            REQUIRE(photon::is_finite(h->point));
            CHECK(std::fabs(glm::length(h->point) - 1.0) <= 4 * eps);
        }
    }
}

TEST_CASE("TIR at its boundary: leaving ior 1.000293 near 88.6 degrees", "[extremes][tir]") {
    // Snell leaving ior 1.000293 into vacuum: eta = 1.000293, critical angle asin(1/eta) = 88.613
    // degrees; the spec policy leaves with eta = n1 * ior = 1.000293^2 (critical 88.04 degrees).
    // The boundary the code draws is where 1 - eta^2 (1 - c^2) changes sign; its rounding
    // (~3 eps) moves the boundary by ~3 eps / (2 eta^2 sin cos) < 1e-13 rad here: 1e-12 rad is
    // the stated bound; 1e-9 rad either side of it must be decided right.
    const photon::dvec3 n{0, 1, 0}, t{1, 0, 0};
    struct row { const char* what; double eta; bool spec; };
    const row rows[] = {{"snell, leaving 1.000293", 1.000293, false},
                        {"spec, leaving 1.000293", 1.000293 * 1.000293, true}};
    for (const row& r : rows) {
        INFO(r.what);
        const double critical = std::asin(1.0 / r.eta);
        auto refract = [&](double theta) {
            const photon::dvec3 u = incident(n, t, theta);
            return r.spec ? photon::refract_spec(u, n, r.eta) : photon::refract_snell(u, n, r.eta);
        };
        const auto below = refract(critical - 1e-9);
        REQUIRE(bool(below));
        CHECK(photon::is_finite(*below));
        CHECK(std::fabs(glm::length(*below) - 1.0) <= 4 * eps);
        CHECK(glm::dot(*below, n) < 0.0); // it still crosses, nearly tangent
        CHECK_FALSE(refract(critical + 1e-9));
        double lo = critical - 1e-6, hi = critical + 1e-6; // refracts at lo, reflects at hi
        for (int i = 0; i < 100; ++i) {
            const double mid = (lo + hi) / 2;
            (refract(mid) ? lo : hi) = mid;
        }
        WARN(r.what << ": critical angle " << critical * 180 / std::numbers::pi << " deg, code's boundary off by "
                    << lo - critical << " rad");
        CHECK(std::fabs(lo - critical) <= 1e-12);
    }
    // The policies themselves: spec_refraction leaving (u.N > 0) at 88.5 degrees reflects, Snell
    // (n_outside 1) at 88.5 degrees still refracts.
    const double theta = 88.5 * std::numbers::pi / 180;
    const photon::dvec3 leaving{std::sin(theta), std::cos(theta), 0}; // inside, going out through N
    CHECK_FALSE(photon::spec_refraction{}.transmit(leaving, n, 1.000293));
    CHECK(bool(photon::snell_refraction{}.transmit(leaving, n, 1.000293)));
}

TEST_CASE("TIR at its boundary: a dense glass", "[extremes][tir]") {
    // Flint-like ior 1.9: critical angle asin(1/1.9) = 31.76 degrees; 1e-9 rad either side.
    const photon::dvec3 n{0, 1, 0}, t{0, 0, 1};
    const double eta = 1.9, critical = std::asin(1.0 / eta);
    for (bool spec : {false, true}) {
        INFO((spec ? "spec" : "snell"));
        auto refract = [&](double theta) {
            const photon::dvec3 u = incident(n, t, theta);
            return spec ? photon::refract_spec(u, n, eta) : photon::refract_snell(u, n, eta);
        };
        REQUIRE(bool(refract(critical - 1e-9)));
        CHECK(photon::is_finite(*refract(critical - 1e-9)));
        CHECK_FALSE(refract(critical + 1e-9));
    }
    // The tracer mirrors a photon at TIR: a photon inside a dense glass sphere, past the critical
    // angle, stays inside until the bounce limit.
    scene_t s;
    s.add(photon::sphere{{0, 0, 0}, 1}, s.add_material(glass(1.9)), "ball", "sphere");
    s.add(photon::plane::through({0, -5, 0}, {0, 1, 0}), s.add_material(opaque()), "floor", "plane");
    s.add_light({"l", {0, 0, 0}, {1, 1, 1}});
    const photon::photon_tracer<scene_t, photon::spec_bundle::with_refraction<photon::snell_refraction>> tracer(s);
    photon::spec_rand rng(1);
    // From (0, 0.9, 0) along +x: it meets the sphere at 64 degrees from the normal, > 31.76.
    photon::photon_t p({0, 0.9, 0}, {1, 0, 0});
    CHECK(tracer.caustic(p, rng) == photon::path_end::bounce_limit);
    CHECK(glm::length(p.origin()) < 1.0);
}

TEST_CASE("ior exactly 1 leaves a Snell direction unchanged", "[extremes][ior1]") {
    // With eta = 1, eta (u + c n) - cos_t n is u exactly in real arithmetic. In double the only
    // loss is cos_t = sqrt(1 - (1 - c^2)): 1 - c^2 rounds by eps/2, so cos_t = sqrt(c^2 +- eps/2),
    // off by at most min(sqrt(eps/2), eps / (4c)); plus a few eps from the sums and normalize.
    // Bound: 4 eps + min(sqrt(eps), eps / c). Entering and leaving, Snell's policy with
    // n_outside 1 and ior 1.
    std::mt19937_64 gen(99);
    std::uniform_real_distribution<double> uni(-1, 1);
    const photon::snell_refraction snell{};
    double worst = 0, worst_grazing = 0;
    for (int i = 0; i < 100'000; ++i) {
        const photon::dvec3 n = glm::normalize(photon::dvec3(uni(gen), uni(gen), uni(gen)));
        photon::dvec3 u = glm::normalize(photon::dvec3(uni(gen), uni(gen), uni(gen)));
        if (i % 10 == 0) // every tenth grazing: c down to 1e-12
            u = glm::normalize(u - glm::dot(u, n) * n + std::pow(10.0, -12 * std::fabs(uni(gen))) * n);
        const auto w = snell.transmit(u, n, 1.0);
        REQUIRE(bool(w));
        const double c = std::fabs(glm::dot(u, n));
        const double error = glm::length(*w - u);
        const double bound = 4 * eps + std::fmin(std::sqrt(eps), eps / c);
        (c < 1e-4 ? worst_grazing : worst) = std::fmax(c < 1e-4 ? worst_grazing : worst, error / bound);
        CHECK(error <= bound);
    }
    WARN("ior 1: max error / bound = " << worst << " (cos > 1e-4), " << worst_grazing << " (grazing)");
    // At normal incidence it is exact.
    CHECK(*snell.transmit({0, -1, 0}, {0, 1, 0}, 1.0) == photon::dvec3(0, -1, 0));
}

TEST_CASE("coordinates near 1e6: airball translated by 1e6 gives the same caustic", "[extremes][far]") {
    // The same seed draws the same directions; only rounding differs (ulp(1e6) = 1.2e-10), so the
    // caustic on the floor must match the untranslated one to far better than 0.01 units.
    const photon::dvec3 shift{1e6, 1e6, -1e6};
    auto run = [&](photon::dvec3 offset) {
        photon::scene_description d = photon::read_scene_file(PHOTON_SCENES_DIR "/airball.txt");
        for (auto& l : d.lights) l.location += offset;
        for (auto& o : d.objects) {
            if (auto* g = std::get_if<photon::sphere_description>(&o.geometry)) g->center += offset;
            if (auto* g = std::get_if<photon::plane_description>(&o.geometry)) g->point += offset;
        }
        const scene_t s = photon::make_scene<scene_t>(d);
        photon::photon_tracer<scene_t> tracer(s, photon::test::options_with(3));
        return tracer.shoot({5000, 5000});
    };
    const auto home = run({0, 0, 0});
    const auto far = run(shift);
    require_finite(far.caustic.photons);
    require_finite(far.global.photons);
    REQUIRE(far.caustic.photons.size() == home.caustic.photons.size());
    REQUIRE(far.global.photons.size() == home.global.photons.size());
    photon::dvec3 c_home(0), c_far(0);
    std::size_t same_surface = 0;
    for (std::size_t i = 0; i < home.caustic.photons.size(); ++i) {
        c_home += home.caustic.photons[i].position();
        c_far += far.caustic.photons[i].position() - shift;
        same_surface += home.caustic.photons[i].surface() == far.caustic.photons[i].surface();
    }
    const double n = static_cast<double>(home.caustic.photons.size());
    WARN("airball at 1e6: caustic centroid moved by " << glm::length(c_far / n - c_home / n) << "; "
                                                       << same_surface << " of " << n << " on the same surface");
    CHECK(glm::length(c_far / n - c_home / n) < 0.01);
    CHECK(same_surface >= 0.99 * n);
}

TEMPLATE_TEST_CASE("spheres of radius 1e-6: hits on the surface, through and out again", "[extremes][tiny]", float,
                   double) {
    // A sphere of radius 1e-6 at (0.5, 0.25, 0) hit from 1 unit away. The robust hit point is
    // centre + r n: each coordinate rounds once or twice, so it lies within 8 eps (|c| + r) of the
    // sphere. A Snell refraction into it (ior 1.5), spawned, must meet the far side at the chord
    // 2 r cos(theta_t), to 1e-3 relative. Double only: its spawn margin (65536 eps |p| = 8e-12
    // here) is far below 1e-3 r; float's (64 eps |p| = 4e-6) is larger than the sphere, so a
    // float photon cannot pass through a sphere this small this far from the origin, and float
    // checks only the hit.
    using T = TestType;
    const T teps = std::numeric_limits<T>::epsilon();
    const photon::vec3<T> center{T(0.5), T(0.25), T(0)};
    const T r = T(1e-6);
    const photon::basic_sphere<T> s{center, r};
    std::mt19937_64 gen(5);
    std::uniform_real_distribution<double> uni(-1, 1);
    int hits = 0;
    double worst_surface = 0, worst_chord = 0;
    for (int i = 0; i < 20'000; ++i) {
        const photon::dvec3 aim = photon::dvec3(center) + 0.9 * double(r) * photon::dvec3(uni(gen), uni(gen), uni(gen)) / std::sqrt(3.0);
        const photon::dvec3 from = photon::dvec3(center) + glm::normalize(photon::dvec3(uni(gen), uni(gen), uni(gen)));
        const photon::basic_ray<T> ray(photon::vec3<T>(from), photon::vec3<T>(glm::normalize(aim - from)));
        const auto h = s.intersect(ray, T(0), std::numeric_limits<T>::infinity());
        if (!h) continue; // float: the aim point's rounding (ulp 6e-8 of 0.5) may miss the sphere
        ++hits;
        const double surface = std::fabs(glm::length(photon::dvec3(h->point) - photon::dvec3(center)) - double(r));
        worst_surface = std::fmax(worst_surface, surface / (8 * teps * (0.5 + double(r))));
        CHECK(surface <= 8 * teps * (glm::length(photon::dvec3(center)) + double(r)));
        if constexpr (std::is_same_v<T, double>) {
            const auto w = photon::refract_snell(ray.direction(), h->normal, T(1) / T(1.5));
            REQUIRE(bool(w));
            const photon::basic_ray<T> inside(photon::spawn_origin(*h, *w), *w);
            const auto far = s.intersect(inside, T(0), std::numeric_limits<T>::infinity());
            REQUIRE(bool(far));
            const double chord = -2.0 * double(r) * glm::dot(*w, h->normal);
            worst_chord = std::fmax(worst_chord, std::fabs(far->t - chord) / chord);
            CHECK(std::fabs(far->t - chord) <= 1e-3 * chord);
        }
    }
    WARN("radius 1e-6 (" << (sizeof(T) == 4 ? "float" : "double") << "): " << hits
                         << " hits, max surface distance / (8 eps (|c|+r)) = " << worst_surface
                         << ", max chord error (relative) = " << worst_chord);
    CHECK(hits > 10'000);
}

namespace {
// Spawns on random spheres and planes: a reflected ray must never meet the surface again (a
// sphere is convex; a plane is flat); a ray refracted into a sphere must meet it only at the far
// side: t within the spawn margin's effect (4 margin / cos(theta_t)) plus 16 eps (|c| + r) /
// cos(theta_t) of the chord 2 r cos(theta_t); a ray refracted through a plane never again.
// Precondition, from spawn_origin's contract (a margin relative to max(|p|, |c| + r)): the sphere
// is larger than 1000 margins; smaller ones are skipped and counted.
template <class T>
struct spawn_stats {
    int spawns = 0, rehits = 0, short_chords = 0, skipped_small = 0;
};

template <class T>
T spawn_margin(const photon::vec3<T>& p, T error_scale = T(0)) {
    return std::numeric_limits<T>::epsilon() * (std::is_same_v<T, float> ? T(64) : T(65536)) *
           std::fmax(photon::max_abs_component(p), error_scale);
}

template <class T>
spawn_stats<T> spawn_on_spheres(std::uint64_t seed, double center_scale, double origin_aim, int count) {
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<double> uni(-1, 1), expo(-3, 2);
    spawn_stats<T> out;
    const T inf = std::numeric_limits<T>::infinity();
    const double teps = std::numeric_limits<T>::epsilon();
    // Radii 1e-3 .. 1e2 times max(1, centre scale / 100); bounded attempts (small spheres are
    // skipped, and float at 1e6 skips most).
    for (long attempt = 0; out.spawns < count && attempt < 50L * count; ++attempt) {
        const double radius = std::pow(10.0, expo(gen)) * std::fmax(1.0, center_scale / 100);
        photon::dvec3 c = center_scale * photon::dvec3(uni(gen), uni(gen), uni(gen));
        // origin_aim > 0: a sphere through the world origin, hit within origin_aim * r of it:
        // those points have tiny coordinates but are computed from the centre and the radius.
        if (origin_aim > 0) c = radius * glm::normalize(photon::dvec3(uni(gen), uni(gen), uni(gen)));
        if (radius < 1000 * double(spawn_margin(photon::vec3<T>(c)))) {
            ++out.skipped_small;
            continue;
        }
        const photon::basic_sphere<T> s{photon::vec3<T>(c), T(radius)};
        photon::dvec3 aim = c + radius * 0.999 * glm::normalize(photon::dvec3(uni(gen), uni(gen), uni(gen)));
        if (origin_aim > 0) aim = origin_aim * radius * photon::dvec3(uni(gen), uni(gen), uni(gen));
        const photon::dvec3 from = aim + 3 * radius * glm::normalize(photon::dvec3(uni(gen), uni(gen), uni(gen)));
        const photon::basic_ray<T> ray(photon::vec3<T>(from), photon::vec3<T>(glm::normalize(aim - from)));
        const auto h = s.intersect(ray, T(0), inf);
        if (!h || glm::dot(ray.direction(), h->normal) >= T(0)) continue; // want a hit from outside
        ++out.spawns;
        const photon::vec3<T> mirror = photon::reflect(ray.direction(), h->normal);
        const photon::basic_ray<T> away(photon::spawn_origin(*h, mirror), mirror);
        if (s.intersect(away, T(0), inf)) ++out.rehits;
        if (auto w = photon::refract_snell(ray.direction(), h->normal, T(1) / T(1.5))) {
            const photon::basic_ray<T> in(photon::spawn_origin(*h, *w), *w);
            const auto far = s.intersect(in, T(0), inf);
            const double cos_t = -double(glm::dot(*w, h->normal));
            const double chord = 2.0 * radius * cos_t;
            const double tolerance = (4 * double(spawn_margin(h->point, h->error_scale)) + 16 * teps * (glm::length(c) + radius)) / cos_t;
            if (!far || far->t < chord / 2) ++out.rehits; // met the entry side again, or nothing
            else if (std::fabs(double(far->t) - chord) > tolerance) ++out.short_chords;
        }
    }
    return out;
}

template <class T>
spawn_stats<T> spawn_on_planes(std::uint64_t seed, double scale, int count) {
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<double> uni(-1, 1);
    spawn_stats<T> out;
    const T inf = std::numeric_limits<T>::infinity();
    while (out.spawns < count) {
        const photon::dvec3 point = scale * photon::dvec3(uni(gen), uni(gen), uni(gen));
        const photon::basic_plane<T> pl = photon::basic_plane<T>::through(
            photon::vec3<T>(point), photon::vec3<T>(photon::dvec3(uni(gen), uni(gen), uni(gen))));
        const photon::dvec3 from = point + scale * photon::dvec3(uni(gen), uni(gen), uni(gen));
        const photon::dvec3 to = point + scale * 0.5 * photon::dvec3(uni(gen), uni(gen), uni(gen));
        const photon::basic_ray<T> ray(photon::vec3<T>(from), photon::vec3<T>(glm::normalize(to - from)));
        const auto h = pl.intersect(ray, T(0), inf);
        if (!h) continue;
        ++out.spawns;
        const photon::vec3<T> mirror = photon::reflect(ray.direction(), h->normal);
        if (pl.intersect(photon::basic_ray<T>(photon::spawn_origin(*h, mirror), mirror), T(0), inf))
            ++out.rehits;
        const photon::vec3<T> facing = glm::dot(ray.direction(), h->normal) < T(0) ? h->normal : -h->normal;
        if (auto w = photon::refract_snell(ray.direction(), facing, T(1) / T(1.5)))
            if (pl.intersect(photon::basic_ray<T>(photon::spawn_origin(*h, *w), *w), T(0), inf))
                ++out.rehits;
    }
    return out;
}
} // namespace

TEMPLATE_TEST_CASE("rays spawned after reflection and refraction never re-hit the surface", "[extremes][spawn]", float,
                   double) {
    using T = TestType;
    const char* type = sizeof(T) == 4 ? "float" : "double";
    struct sphere_case { const char* what; double scale; };
    const sphere_case cases[] = {{"spheres, centres within 100", 100}, {"spheres, centres near 1e6", 1e6}};
    std::uint64_t seed = 40;
    for (const auto& c : cases) {
        INFO(c.what << ", seed " << seed);
        const auto r = spawn_on_spheres<T>(seed++, c.scale, 0.0, 20'000);
        WARN("spawn, " << type << ", " << c.what << ": " << r.spawns << " spawns, " << r.rehits << " re-hits, "
                       << r.short_chords << " far-side hits off the chord; " << r.skipped_small
                       << " spheres under 1000 margins skipped");
        CHECK(r.spawns > 1000);
        CHECK(r.rehits == 0);
        CHECK(r.short_chords == 0);
    }
    for (double scale : {10.0, 1e6}) {
        INFO("planes, scale " << scale << ", seed " << seed);
        const auto r = spawn_on_planes<T>(seed++, scale, 20'000);
        WARN("spawn, " << type << ", planes at scale " << scale << ": " << r.spawns << " spawns, " << r.rehits
                       << " re-hits");
        CHECK(r.rehits == 0);
    }
}

// Where a sphere passes near the world origin, |p| is tiny but p = c + r n is rounded relative to
// |c| + r. A margin relative to |p| alone fell below that rounding and reflected rays re-hit the
// sphere (6,143 of 20,000 spawns in double within 1e-7 r of the origin, 5,751 in float within
// 1e-3 r); the hit now carries |c| + r as its error scale and the margin follows it.
TEMPLATE_TEST_CASE("rays spawned near the origin on a sphere through it never re-hit it", "[extremes][spawn]",
                   float, double) {
    using T = TestType;
    const double aim = std::is_same_v<T, float> ? 1e-3 : 1e-7;
    const std::uint64_t seed = 42;
    INFO("seed " << seed << ", hits within " << aim << " r of the origin");
    const auto r = spawn_on_spheres<T>(seed, 0.0, aim, 20'000);
    WARN("spawn, " << (sizeof(T) == 4 ? "float" : "double") << ", spheres through the origin, hit within " << aim
                   << " r of it: " << r.spawns << " spawns, " << r.rehits << " re-hits, " << r.short_chords
                   << " far-side hits off the chord");
    CHECK(r.rehits == 0);
    CHECK(r.short_chords == 0);
}

TEMPLATE_TEST_CASE("rays parallel to a plane", "[extremes][parallel]", float, double) {
    using T = TestType;
    const T inf = std::numeric_limits<T>::infinity();
    const photon::basic_plane<T> floor = photon::basic_plane<T>::through({T(0), T(-0.2), T(0)}, {0, 1, 0});
    // Exactly parallel, above, below and in the plane: no hit (no single point).
    for (T y : {T(1), T(-1), T(-0.2)})
        CHECK_FALSE(floor.intersect(photon::basic_ray<T>({0, y, 0}, {1, 0, 0}), T(0), inf));
    // Starting on the plane and leaving it: t = 0 is not a hit (t > t_min = 0).
    CHECK_FALSE(floor.intersect(photon::basic_ray<T>({3, T(-0.2), 1}, glm::normalize(photon::vec3<T>(1, 1, 0))), T(0), inf));
    // Nearly parallel, down to the smallest denormal slope: a hit is finite and on the plane
    // (within 4 eps of its distance, after the re-projection), or t overflowed and it misses.
    for (T slope = T(1e-3); slope > T(0); slope /= T(16)) {
        INFO("slope " << slope);
        const photon::basic_ray<T> ray({0, 1, 0}, {1, -slope, 0});
        if (auto h = floor.intersect(ray, T(0), inf)) {
            REQUIRE(std::isfinite(h->t));
            if (!photon::is_finite(h->point)) continue; // t * d overflowed: not stored by the tracer
            CHECK(std::fabs(h->point.y - T(-0.2)) <= 4 * std::numeric_limits<T>::epsilon() * std::fmax(T(1), photon::max_abs_component(h->point)));
        }
    }
    // The tracer never stores a non-finite photon even then.
    scene_t s;
    s.add(photon::plane::through({0, -0.2, 0}, {0, 1, 0}), s.add_material(opaque()), "floor", "plane");
    s.add_light({"l", {0, 1, 0}, {1, 1, 1}});
    const photon::photon_tracer<scene_t> tracer(s);
    photon::spec_rand rng(1);
    photon::photon_t p({0, 1, 0}, glm::normalize(photon::dvec3(1, -1e-300, 0)));
    const auto end = tracer.global(p, rng);
    CHECK((end == photon::path_end::escaped || end == photon::path_end::non_finite ||
           (end == photon::path_end::stored && photon::is_finite(p.position()))));
}

TEST_CASE("a light inside a sphere", "[extremes][light]") {
    // Inside the transparent sphere: every caustic photon leaves through it and lands; inside an
    // opaque absorbing sphere: every global photon sticks on its inside, and no caustic photon
    // can exist (opaque first hit), which must end in bounded time with a note.
    {
        scene_t s;
        s.add(photon::sphere{{4, 2, -1}, 2}, s.add_material(glass(1.000293)), "vitreous", "sphere");
        s.add(photon::plane::through({0, -0.2, 0}, {0, 1, 0}), s.add_material(opaque()), "floor", "plane");
        s.add_light({"inside", {4, 2.5, -1}, {1, 1, 1}});
        photon::photon_tracer<scene_t> tracer(s, photon::test::options_with(9));
        const auto r = tracer.shoot({5000, 5000});
        require_finite(r.caustic.photons);
        require_finite(r.global.photons);
        CHECK(r.caustic.photons.size() == 5000);
        CHECK(r.caustic.stats.opaque_first_hit == 0); // the first hit is always the glass
        for (const auto& p : r.caustic.photons) CHECK(p.position().y == Approx(-0.2).margin(1e-12));
    }
    {
        scene_t s;
        s.add(photon::sphere{{0, 0, 0}, 1}, s.add_material(opaque()), "shell", "sphere");
        s.add(photon::sphere{{5, 0, 0}, 1}, s.add_material(glass(1.5)), "glass", "sphere");
        s.add_light({"inside", {0.3, -0.2, 0.1}, {1, 1, 1}});
        photon::photon_tracer<scene_t> tracer(s, photon::test::options_with(9, 20'000));
        const auto r = tracer.shoot({100, 5000});
        require_finite(r.global.photons);
        CHECK(r.global.photons.size() == 5000);
        for (const auto& p : r.global.photons) CHECK(glm::length(p.position()) == Approx(1.0).margin(8 * eps));
        CHECK(r.caustic.photons.size() == 0);
        CHECK(r.caustic.stats.gave_up);
        CHECK(r.caustic.stats.emitted == 20'000);
        CHECK_FALSE(r.caustic.stats.note.empty());
    }
}

TEST_CASE("a light on a surface", "[extremes][light]") {
    // On the glass sphere's top and on the floor: photons leaving a surface at t = 0 must not hit
    // it there (t > 0); everything stored is finite and on a surface.
    for (const photon::dvec3 where : {photon::dvec3{4, 4, -1}, photon::dvec3{4, -0.2, 1}}) {
        INFO("light at (" << where.x << ", " << where.y << ", " << where.z << ")");
        photon::scene_description d = photon::read_scene_file(PHOTON_SCENES_DIR "/airball.txt");
        d.lights[0].location = where;
        const scene_t s = photon::make_scene<scene_t>(d);
        photon::photon_tracer<scene_t> tracer(s, photon::test::options_with(21, 50'000));
        const auto r = tracer.shoot({3000, 3000});
        require_finite(r.caustic.photons);
        require_finite(r.global.photons);
        CHECK(r.global.photons.size() == 3000);
        // Every stored photon lies on the surface it names (distance to it within 1e-9).
        for (const auto* pass : {&r.caustic.photons, &r.global.photons}) {
            for (const auto& p : *pass) {
                double distance = 1e300;
                std::uint32_t k = 0;
                s.for_each_object([&](const auto& shape, std::uint32_t surface) {
                    if (surface != p.surface()) return;
                    if constexpr (std::is_same_v<std::decay_t<decltype(shape)>, photon::sphere>)
                        distance = std::fabs(glm::length(p.position() - shape.center) - shape.radius);
                    else
                        distance = std::fabs(glm::dot(shape.normal, p.position()) - shape.distance);
                    ++k;
                });
                REQUIRE(k == 1);
                CHECK(distance < 1e-9);
            }
        }
    }
}

TEST_CASE("no photon ever has a NaN or infinite coordinate: airball, both bundles", "[extremes][finite]") {
    const scene_t s = photon::make_scene<scene_t>(photon::read_scene_file(PHOTON_SCENES_DIR "/airball.txt"));
    {
        photon::photon_tracer<scene_t> tracer(s, photon::test::options_with(12));
        const auto r = tracer.shoot({20'000, 20'000});
        require_finite(r.caustic.photons);
        require_finite(r.global.photons);
        CHECK(r.caustic.stats.non_finite + r.global.stats.non_finite == 0);
    }
    {
        photon::photon_tracer<scene_t, photon::physical_bundle> tracer(s, photon::test::options_with(12));
        const auto r = tracer.shoot({20'000, 20'000});
        require_finite(r.caustic.photons);
        require_finite(r.global.photons);
        CHECK(r.caustic.stats.non_finite + r.global.stats.non_finite == 0);
    }
}
