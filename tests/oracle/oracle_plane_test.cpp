// The exact oracle for planes: basic_plane<float/double>::intersect against CGAL Epeck's exact
// do_intersect (hit/miss) and intersection (the hit point), 10^5 rays a case, generic and nearly
// parallel (|n.d| = 2^k eps, k in [-10, 20]). The plane is the one the routine stores:
// dot(normal, x) = distance with the rounded normal and distance.
//
// Error analysis (u = eps/2, unit n and d, first order):
// - num = distance - n.o has absolute error <= gamma3 |o| + u |distance| (gamma3 ~ 3u), den = n.d
//   <= gamma3: the hit/miss decision (the sign of num/den) can be wrong only where
//   |num| <= 2 (3u |o| + u |distance|) or |den| <= 6u (a factor 2 of slack);
// - t's relative error <= 2 ((3u |o| + u |dist|) / |num| + 3u / |den| + 3u);
// - the re-projected point's residual |n.p - distance| <= 4 eps (|p| + |distance|): the
//   correction (n.p - distance) n is computed to gamma3 |p| + u |distance| and the result rounds
//   once more (u |p| per coordinate). Without the re-projection (o + t d) it is reported.
#include "ray_cases.hpp"
#include "report.hpp"

#include <photon/scene/plane.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace {
using EK = CGAL::Exact_predicates_exact_constructions_kernel;
constexpr int plane_rays_per_case = 100'000;

template <class T>
EK::Point_3 point(const photon::vec3<T>& v) { return {double(v.x), double(v.y), double(v.z)}; }
template <class T>
EK::Vector_3 vector(const photon::vec3<T>& v) { return {double(v.x), double(v.y), double(v.z)}; }

struct plane_figures {
    int rays = 0, disagreements = 0, outside_band = 0, exact_parallel_band = 0, points = 0;
    double worst_t_ratio = 0, worst_residual_ratio = 0, worst_point_ratio = 0;
    double max_t_rel = 0, max_residual = 0, max_residual_unprojected = 0; // residuals in eps (|p| + |dist|)
};

template <class T>
plane_figures run_plane_case(bool nearly_parallel, std::uint64_t seed) {
    const double eps = std::numeric_limits<T>::epsilon(), u = eps / 2;
    photon::oracle::generator gen(seed);
    plane_figures out;
    for (int i = 0; i < plane_rays_per_case; ++i) {
        const auto p = gen.plane<T>(nearly_parallel);
        const photon::basic_plane<T> pl{p.normal, p.distance};
        const photon::basic_ray<T> ray(p.origin, p.direction);
        const auto hit = pl.intersect(ray, T(0), std::numeric_limits<T>::infinity());
        const EK::Plane_3 plane(double(p.normal.x), double(p.normal.y), double(p.normal.z), -double(p.distance));
        const EK::Ray_3 exact_ray(point(p.origin), vector(p.direction));
        const bool exact_hit = CGAL::do_intersect(exact_ray, plane);
        ++out.rays;
        const EK::Vector_3 n = plane.orthogonal_vector();
        const EK::FT num = -plane.d() - n * (exact_ray.source() - CGAL::ORIGIN);
        const EK::FT den = n * exact_ray.to_vector();
        const double o_norm = glm::length(photon::dvec3(p.origin)), dist = std::fabs(double(p.distance));
        const double num_d = std::fabs(CGAL::to_double(num)), den_d = std::fabs(CGAL::to_double(den));
        const bool in_band = num_d <= 2 * (3 * u * o_norm + u * dist) || den_d <= 6 * u;
        out.exact_parallel_band += den_d <= 6 * u;
        if (bool(hit) != exact_hit) {
            ++out.disagreements;
            if (!in_band) ++out.outside_band;
            continue;
        }
        if (!hit) continue;
        ++out.points;
        const auto x = CGAL::intersection(exact_ray, plane);
        REQUIRE(bool(x));
        const EK::Point_3* exact_point = boost::get<EK::Point_3>(&*x);
        REQUIRE(exact_point != nullptr);
        const EK::FT t_exact = num / den;
        const double t = CGAL::to_double(t_exact);
        const double dt = std::fabs(CGAL::to_double(EK::FT(double(hit->t)) - t_exact));
        const double t_bound = 2 * t * ((3 * u * o_norm + u * dist) / num_d + 3 * u / den_d + 3 * u);
        const double p_norm = glm::length(photon::dvec3(hit->point));
        auto residual_of = [&](const photon::vec3<T>& q) {
            return std::fabs(CGAL::to_double(n * (point(q) - CGAL::ORIGIN) + plane.d()));
        };
        const double residual = residual_of(hit->point);
        const double unprojected = residual_of(ray.at(hit->t));
        const double residual_bound = 4 * eps * (p_norm + dist);
        const double point_error = std::sqrt(CGAL::to_double(CGAL::squared_distance(point(hit->point), *exact_point)));
        const double point_bound = t_bound + eps * (o_norm + t) + residual_bound;
        out.worst_t_ratio = std::max(out.worst_t_ratio, dt / t_bound);
        out.worst_residual_ratio = std::max(out.worst_residual_ratio, residual / residual_bound);
        out.worst_point_ratio = std::max(out.worst_point_ratio, point_error / point_bound);
        out.max_t_rel = std::max(out.max_t_rel, dt / t);
        out.max_residual = std::max(out.max_residual, residual / (eps * (p_norm + dist)));
        out.max_residual_unprojected = std::max(out.max_residual_unprojected, unprojected / (eps * (p_norm + dist)));
    }
    return out;
}

// A priori rate bounds: nearly parallel, |n.d| = 2^k eps, k uniform on [-10, 20]; the band
// |n.d| <= 6u = 3 eps, widened by the rounding of d (|d(n.d)| <= ~eps), is k <= 2: 12/30 = 40 %.
// Generic: |n.d| <= 3 eps has probability 3 eps (n.d is uniform on [-1, 1]) and |num| inside its
// band ~ 3 eps |o| / 20: below 1e-5 in float (Poisson mean < 1 in 10^5: at most 6, P(>= 7) < 1e-4),
// 0 in double.
template <class T>
double rate_bound(bool nearly_parallel) {
    if (nearly_parallel) return 12.0 / 30.0;
    return std::is_same_v<T, float> ? 6.0 / plane_rays_per_case : 0.0;
}

template <class T>
void check_plane_case(bool nearly_parallel, std::uint64_t seed) {
    const char* type = std::is_same_v<T, float> ? "float" : "double";
    const char* kind = nearly_parallel ? "nearly parallel" : "generic";
    INFO(type << ", " << kind << ", seed " << seed);
    const plane_figures r = run_plane_case<T>(nearly_parallel, seed);
    const double rate = double(r.disagreements) / r.rays;
    char row[512];
    std::snprintf(row, sizeof row,
                  "| plane | %s | %s | %d | %d (%.3g %%) | %.3g %% | %d | %d | %.3g | %.2f | %.2f | %.2f (%.3g unprojected) | %.2f |",
                  type, kind, r.rays, r.disagreements, 100 * rate, 100 * rate_bound<T>(nearly_parallel), r.outside_band,
                  r.points, r.max_t_rel, r.worst_t_ratio, r.worst_point_ratio, r.max_residual,
                  r.max_residual_unprojected, r.worst_residual_ratio);
    photon::oracle::report_row(row);
    CHECK(r.outside_band == 0);
    CHECK(rate <= rate_bound<T>(nearly_parallel));
    CHECK(r.worst_t_ratio <= 1.0);
    CHECK(r.worst_point_ratio <= 1.0);
    CHECK(r.worst_residual_ratio <= 1.0);
}
} // namespace

TEST_CASE("oracle: ray-plane hit/miss and hit points against CGAL Epeck", "[oracle][plane]") {
    photon::oracle::report_row("| shape | type | case | rays | disagreements | rate bound | outside band | exact points | "
                               "max t rel. error | max t err / bound | max point err / bound | "
                               "max residual / eps(|p|+|d|) | max residual / bound |");
    photon::oracle::report_row("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    std::uint64_t seed = 200;
    for (bool parallel : {false, true}) {
        ++seed;
        check_plane_case<float>(parallel, seed);
        check_plane_case<double>(parallel, seed);
    }
}
