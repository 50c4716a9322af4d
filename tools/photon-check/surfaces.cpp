// The on-surface decision in exact arithmetic: the only translation unit of photon-check that
// includes CGAL.
#include "surfaces.hpp"

#include <photon/core/parse_error.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace photon::check {

namespace {
using kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using exact = kernel::FT;

exact dot(const exact (&a)[3], const exact (&b)[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
} // namespace

double tolerance(const dvec3& x) noexcept {
    return relative_tolerance * std::max({1.0, std::fabs(x.x), std::fabs(x.y), std::fabs(x.z)});
}

double surface::distance(const dvec3& x) const noexcept {
    if (is_plane()) return std::fabs(glm::dot(unit_normal, x - point));
    return std::fabs(glm::length(x - point) - radius);
}

void surface::coordinates(const dvec3& x, double& a, double& b) const noexcept {
    const dvec3 d = x - point;
    if (is_plane()) {
        a = glm::dot(d, u_axis);
        b = glm::dot(d, v_axis);
        return;
    }
    const double length = glm::length(d);
    a = length > 0.0 ? std::clamp(d.y / length, -1.0, 1.0) : 0.0;
    b = std::atan2(d.z, d.x);
}

std::vector<surface> surfaces_of(const scene_description& d) {
    std::vector<surface> out;
    for (const auto& o : d.objects) {
        surface s;
        s.name = o.name;
        s.material = o.material;
        if (const auto* p = std::get_if<plane_description>(&o.geometry)) {
            s.kind = surface::kind_type::plane;
            s.point = p->point;
            s.normal = p->normal;
            s.unit_normal = glm::normalize(p->normal);
            // u: the axis least aligned with the normal, made orthogonal to it; v = n x u.
            const dvec3 n = s.unit_normal;
            const dvec3 a = std::fabs(n.x) <= std::fabs(n.y) && std::fabs(n.x) <= std::fabs(n.z)
                                ? dvec3(1, 0, 0)
                                : (std::fabs(n.y) <= std::fabs(n.z) ? dvec3(0, 1, 0) : dvec3(0, 0, 1));
            s.u_axis = glm::normalize(a - glm::dot(a, n) * n);
            s.v_axis = glm::cross(n, s.u_axis);
        } else if (const auto* q = std::get_if<sphere_description>(&o.geometry)) {
            s.kind = surface::kind_type::sphere;
            s.point = q->center;
            s.radius = q->radius;
        } else {
            throw parse_error(o.where, "photon-check knows spheres and planes only; '" + o.name +
                                           "' is a " + o.kind);
        }
        out.push_back(std::move(s));
    }
    return out;
}

bool on_surface(const surface& s, const dvec3& x) {
    const exact tol(tolerance(x));
    const exact d[3] = {exact(x.x) - exact(s.point.x), exact(x.y) - exact(s.point.y),
                        exact(x.z) - exact(s.point.z)};
    if (s.is_plane()) {
        // |n.(x - p)| / |n| <= tol  <=>  (n.(x - p))^2 <= tol^2 |n|^2
        const exact n[3] = {exact(s.normal.x), exact(s.normal.y), exact(s.normal.z)};
        const exact along = dot(n, d);
        return along * along <= tol * tol * dot(n, n);
    }
    // | |x - c| - r | <= tol  <=>  (r - tol)^2 <= |x - c|^2 <= (r + tol)^2 (lower bound 0 if r <= tol)
    const exact r(s.radius);
    const exact squared = dot(d, d);
    if (squared > (r + tol) * (r + tol)) return false;
    return r <= tol || squared >= (r - tol) * (r - tol);
}

std::size_t surface_of(const std::vector<surface>& surfaces, const dvec3& x) {
    std::size_t best = no_surface;
    double best_distance = std::numeric_limits<double>::infinity();
    const auto largest = [](const dvec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); };
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
        const surface& s = surfaces[i];
        // Clearly off, so no exact test is needed: beyond twice the tolerance plus a generous
        // bound (2^-40 of the magnitudes involved) on the double distance's rounding.
        const double rounding = std::ldexp(largest(x) + largest(s.point) + s.radius, -40);
        const double distance = s.distance(x);
        if (!(distance <= 2.0 * tolerance(x) + rounding)) continue;
        if (distance < best_distance && on_surface(s, x)) {
            best = i;
            best_distance = distance;
        }
    }
    return best;
}

placed_photons place_photons(const std::vector<surface>& surfaces, const std::vector<dvec3>& points) {
    placed_photons out;
    out.points = points;
    out.surface.reserve(points.size());
    for (const dvec3& x : points) out.surface.push_back(surface_of(surfaces, x));
    return out;
}

} // namespace photon::check
