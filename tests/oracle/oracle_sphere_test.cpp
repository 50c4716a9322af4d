// The exact oracle for spheres: photon's ray-sphere routines (naive and robust quadratic, float
// and double) against CGAL. Hit/miss: Epeck's exact do_intersect, 10^5 rays a case. Hit points:
// the with-sqrt kernel (CORE::Expr, ~45 us a ray), on the first 2,000 hits of each case.
//
// Error analysis (u = eps/2, |f| = |origin - centre|, unit direction, first order):
// - robust: l = f - (f.d / d.d) d is off by <= 14 u |f| (f's rounding, the dot, the division and
//   the subtraction), and r^2 - |l|^2 by another 4 u r^2: the computed sign of the discriminant
//   is the exact sign for a line moved by at most 7 eps |f| + eps r. Stated band, with a factor
//   ~2 of slack: delta_robust = 16 eps (|f| + r).
// - naive: b^2 - 4ac with b^2 ~ 4|f|^2 carries ~68 u |f|^2 of rounding, which moves the line by
//   8.5 u |f|^2 / r: delta_naive = 16 eps (|f|^2 / r + |f| + r).
// A hit/miss disagreement is allowed only for a ray whose exact miss distance |D - r| is within
// its formulation's delta; the rate bound follows from how the rays are drawn (ray_cases.hpp).
// Hit points (robust only is bounded; naive is reported): with h the exact half chord,
// |t - t_exact| <= delta (1 + r / h) + sqrt(2 r delta) (the root's sensitivity to the line's
// position, and its square-root behaviour at tangency); the re-projected point is on the sphere
// within 4 eps (r + |p|) (|n| = 1 to 3u, then c + r n rounds once).
#include "ray_cases.hpp"
#include "report.hpp"

#include <photon/scene/sphere.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel_with_sqrt.h>
#include <CGAL/intersections.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace {
using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using SK = CGAL::Exact_predicates_exact_constructions_kernel_with_sqrt;
using photon::oracle::sphere_kind;

constexpr int sphere_rays_per_case = 100'000;
constexpr int exact_points_per_case = 2'000;

template <class K, class T>
typename K::Point_3 point(const photon::vec3<T>& v) {
    return {double(v.x), double(v.y), double(v.z)};
}
template <class K, class T>
typename K::Vector_3 vector(const photon::vec3<T>& v) {
    return {double(v.x), double(v.y), double(v.z)};
}

const char* kind_name(sphere_kind k) {
    switch (k) {
    case sphere_kind::generic: return "generic";
    case sphere_kind::tangent: return "tangent";
    case sphere_kind::far_small_tangent: return "far-small tangent";
    }
    return "?";
}

template <class T, class A>
struct sphere_figures {
    int rays = 0, disagreements = 0, outside_band = 0, points = 0;
    double worst_band_ratio = 0;              // max |D - r| / delta over disagreements
    double worst_t_ratio = 0, worst_surface_ratio = 0; // error / bound (robust bounds, both methods)
    double max_t_rel = 0, max_surface = 0;    // raw: |dt| / t, surface distance / (eps (r + |p|))
};

template <class T>
double delta_for(bool naive, double f, double r) {
    const double eps = std::numeric_limits<T>::epsilon();
    return naive ? 16 * eps * (f * f / r + f + r) : 16 * eps * (f + r);
}

template <class T, class A>
sphere_figures<T, A> run_sphere_case(sphere_kind kind, std::uint64_t seed) {
    constexpr bool naive = std::is_same_v<A, photon::naive_quadratic>;
    const double eps = std::numeric_limits<T>::epsilon();
    photon::oracle::generator gen(seed);
    sphere_figures<T, A> out;
    for (int i = 0; i < sphere_rays_per_case; ++i) {
        const auto p = gen.sphere<T>(kind);
        const photon::basic_sphere<T, A> s{p.center, p.radius};
        const auto hit = s.intersect(photon::basic_ray<T>(p.origin, p.direction), T(0), std::numeric_limits<T>::infinity());
        const EK::Ray_3 ray(point<EK>(p.origin), vector<EK>(p.direction));
        const EK::FT r(double(p.radius));
        const EK::Sphere_3 sphere(point<EK>(p.center), r * r);
        const bool exact_hit = CGAL::do_intersect(ray, sphere);
        ++out.rays;
        const double f = glm::length(photon::dvec3(p.origin) - photon::dvec3(p.center));
        const double radius = double(p.radius);
        if (bool(hit) != exact_hit) {
            ++out.disagreements;
            // The exact miss distance: D^2 = |f|^2 - (f.d)^2 / (d.d); |D - r| ~ |D^2 - r^2| / 2r.
            const EK::Vector_3 fv = ray.source() - sphere.center();
            const EK::Vector_3 d = ray.to_vector();
            const EK::FT fd = fv * d;
            const EK::FT miss_sq = fv * fv - fd * fd / (d * d) - sphere.squared_radius();
            const double miss = std::fabs(CGAL::to_double(miss_sq)) / (2 * radius);
            const double ratio = miss / delta_for<T>(naive, f, radius);
            out.worst_band_ratio = std::max(out.worst_band_ratio, ratio);
            if (ratio > 1) ++out.outside_band;
            continue;
        }
        if (!hit || out.points >= exact_points_per_case) continue;
        // The exact nearest root with the with-sqrt kernel, and the computed point's residuals.
        ++out.points;
        const SK::Vector_3 fv = point<SK>(p.origin) - point<SK>(p.center);
        const SK::Vector_3 d = vector<SK>(p.direction);
        const SK::FT a = d * d, b = fv * d, rr = SK::FT(radius) * SK::FT(radius);
        const SK::FT c = fv * fv - rr;
        const SK::FT disc = b * b - a * c;
        const SK::FT t_exact = (-b - CGAL::sqrt(disc)) / a;
        const double t = CGAL::to_double(t_exact);
        const double dt = std::fabs(CGAL::to_double(SK::FT(double(hit->t)) - t_exact));
        const SK::Vector_3 pc = point<SK>(hit->point) - point<SK>(p.center);
        const double surface = std::fabs(CGAL::to_double(CGAL::sqrt(pc * pc) - SK::FT(radius)));
        const double half_chord = std::sqrt(std::max(0.0, CGAL::to_double(disc / (a * a))));
        const double delta = delta_for<T>(false, f, radius); // the robust bound for both methods
        const double t_bound = delta * (1 + radius / std::max(half_chord, 1e-300)) + std::sqrt(2 * radius * delta);
        const double p_norm = glm::length(photon::dvec3(hit->point));
        const double surface_bound = 4 * eps * (radius + p_norm);
        out.worst_t_ratio = std::max(out.worst_t_ratio, dt / t_bound);
        out.worst_surface_ratio = std::max(out.worst_surface_ratio, surface / surface_bound);
        out.max_t_rel = std::max(out.max_t_rel, dt / t);
        out.max_surface = std::max(out.max_surface, surface / (eps * (radius + p_norm)));
    }
    return out;
}

// The a priori disagreement-rate bounds (see ray_cases.hpp for the draws):
// - tangent kinds: |delta| uniform up to M eps (|f| + r), M = 256; the robust band 16 eps (|f| + r)
//   holds 16/M of the rays, plus ~2/M for the rounding of the inputs: 18/256 = 7.0 %;
// - generic: aim points uniform on a disk of radius 2r, so P(|D - r| <= w) ~ w / r with
//   w = 16 eps (|f| + r) <= 176 eps r: <= 176 eps (4e-14 in double, 2.1e-5 in float). In 10^5
//   rays that is a Poisson mean <= 2.1 in float: at most 10 disagreements (P(>= 11) < 1e-5),
//   and 0 in double.
template <class T>
double robust_rate_bound(sphere_kind kind) {
    if (kind != sphere_kind::generic) return 18.0 / photon::oracle::tangent_spread;
    return std::is_same_v<T, float> ? 10.0 / sphere_rays_per_case : 0.0;
}

template <class T, class A>
sphere_figures<T, A> check_case(sphere_kind kind, std::uint64_t seed) {
    constexpr bool naive = std::is_same_v<A, photon::naive_quadratic>;
    const char* type = std::is_same_v<T, float> ? "float" : "double";
    const char* method = naive ? "naive" : "robust";
    INFO(type << ", " << method << ", " << kind_name(kind) << ", seed " << seed);
    const auto r = run_sphere_case<T, A>(kind, seed);
    const double rate = double(r.disagreements) / r.rays;
    char row[512];
    std::snprintf(row, sizeof row,
                  "| sphere | %s | %s | %s | %d | %d (%.3g %%) | %.3g %% | %d | %.2f | %d | %.3g | %.2f | %.3g | %.2f |", type,
                  method, kind_name(kind), r.rays, r.disagreements, 100 * rate,
                  naive ? std::nan("") : 100 * robust_rate_bound<T>(kind), r.outside_band, r.worst_band_ratio, r.points,
                  r.max_t_rel, r.worst_t_ratio, r.max_surface, r.worst_surface_ratio);
    photon::oracle::report_row(row);
    // Every disagreement lies within its own formulation's rounding band (the error analysis).
    CHECK(r.outside_band == 0);
    if (!naive) {
        CHECK(rate <= robust_rate_bound<T>(kind));
        CHECK(r.worst_t_ratio <= 1.0);
        CHECK(r.worst_surface_ratio <= 1.0);
    }
    return r;
}
} // namespace

TEST_CASE("oracle: ray-sphere hit/miss and hit points against CGAL's exact kernels", "[oracle][sphere]") {
    photon::oracle::report_row("| shape | type | method | case | rays | disagreements | robust rate bound | outside band | "
                               "max band ratio | exact points | max t rel. error | max t err / bound | "
                               "max surface dist / eps(r+|p|) | max surface / bound |");
    photon::oracle::report_row("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    std::uint64_t seed = 100;
    for (sphere_kind kind : {sphere_kind::generic, sphere_kind::tangent, sphere_kind::far_small_tangent}) {
        ++seed;
        const auto fr = check_case<float, photon::robust_quadratic>(kind, seed);
        const auto fn = check_case<float, photon::naive_quadratic>(kind, seed);
        const auto dr = check_case<double, photon::robust_quadratic>(kind, seed);
        const auto dn = check_case<double, photon::naive_quadratic>(kind, seed);
        if (kind == sphere_kind::far_small_tangent) {
            // Where |f| >> r the naive formula is worse: more wrong decisions, points off the sphere.
            CHECK(fn.disagreements > 2 * fr.disagreements);
            CHECK(dn.disagreements > 2 * dr.disagreements);
            CHECK(fn.worst_surface_ratio > 1.0);
            CHECK(dn.worst_surface_ratio > 1.0);
        }
    }
}
