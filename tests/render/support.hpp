#pragma once
// What the render tests (and sppm-bench) share: the closed diffuse sphere of rendering-notes
// ("References that check an image"), a normal quantile for their bounds, and the pixels of
// scenes/mirror-caustic.txt that see the caustic through the mirror ball.
// Conventions: the camera's pixel (i, j) counts j up from the bottom row (scene/camera.hpp); a
// film's pixel index is row-major with row 0 the top row (render/film.hpp), as here.
#include <photon/math/optics.hpp>
#include <photon/math/ray.hpp>
#include <photon/scene/camera.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>
#include <photon/stats/distributions.hpp>

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace photon_test {

using scene_t = photon::scene<photon::sphere, photon::plane>;

/// A Lambert material of albedo rho (no specular lobe).
inline photon::material diffuse_material(std::string name, photon::dvec3 rho) {
    photon::material m;
    m.name = std::move(name);
    m.diffuse = rho;
    m.specular = photon::dvec3(0.0);
    return m;
}

/// The closed diffuse sphere: radius 1 about the origin, albedo rho, a light of power phi at its
/// centre, and a width x height camera inside looking through the image plane z = 0 (its whole film
/// sees the sphere). Every pixel sees L = rho phi / (4 pi^2 (1 - rho)).
inline scene_t closed_sphere(double rho, double phi, int width, int height) {
    scene_t s;
    s.add(photon::sphere{{0, 0, 0}, 1.0}, s.add_material(diffuse_material("wall", photon::dvec3(rho))), "room", "sphere");
    s.add_light({"lamp", {0, 0, 0}, photon::dvec3(phi)});
    photon::camera c;
    c.width = width;
    c.height = height;
    c.world_width = 0.4;
    c.world_height = 0.3;
    c.viewpoint = {0.1, 0.1, 0.5};
    s.set_camera(c);
    return s;
}

/// The z beyond which a standard normal lies with probability `two_sided` (both tails), by bisection.
inline double normal_quantile(double two_sided) {
    double lo = 0.0, hi = 40.0;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (2.0 * photon::stats::normal_survival(mid) > two_sided ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

/// The regularised incomplete beta I_x(a, b) (Numerical Recipes 6.4: its continued fraction by the
/// modified Lentz method, on the side of x where it converges fast).
inline double incomplete_beta(double a, double b, double x) {
    if (x <= 0.0) return 0.0;
    if (x >= 1.0) return 1.0;
    if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - incomplete_beta(b, a, 1.0 - x);
    const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x)) / a;
    const double tiny = 1e-300;
    double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
    d = 1.0 / (std::fabs(d) < tiny ? tiny : d);
    double f = d;
    for (int m = 1; m < 500; ++m) {
        for (const double num : {m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                                 -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))}) {
            d = 1.0 + num * d;
            d = 1.0 / (std::fabs(d) < tiny ? tiny : d);
            c = 1.0 + num / c;
            if (std::fabs(c) < tiny) c = tiny;
            f *= c * d;
        }
        if (std::fabs(c * d - 1.0) < 1e-15) break;
    }
    return front * f;
}

/// P(F > f) for F Fisher-Snedecor with (d1, d2) degrees of freedom.
inline double f_survival(double f, double d1, double d2) { return incomplete_beta(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f)); }

/// P(|T| > t) for T Student with `dof` degrees of freedom.
inline double t_two_sided(double t, double dof) { return incomplete_beta(dof / 2.0, 0.5, dof / (dof + t * t)); }

/// The x at which a decreasing survival function `tail` equals `level`, by bisection on [0, hi].
template <class Tail>
double upper_quantile(Tail&& tail, double level, double hi = 1e4) {
    double lo = 0.0;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (tail(mid) > level ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

/// The pixels of scenes/mirror-caustic*.txt (through `view`) that see the glass ball's caustic in
/// the mirror ball: every one of the pixel's five rays (centre and corners) meets the material
/// "mirror" and, reflected, the floor (material "white", the plane y = under_glass.y) within
/// `reach` of `under_glass`, the floor point under the glass ball. With the corners required, the
/// whole pixel reflects onto the floor (no pixel straddles the mirror's rim, whose other side is the
/// room; `whole_pixel = false`: the centre ray alone, the rule of the first measurement). Row-major
/// film indices, top row first.
template <class Scene>
std::vector<std::size_t> mirror_caustic_region(const Scene& scene, const photon::camera& view, photon::dvec3 under_glass,
                                               double reach, bool whole_pixel = true) {
    const auto lands = [&](const photon::ray_t& r) {
        const auto h = scene.closest_hit(r);
        if (!h || scene.material_at(*h).name != "mirror") return false;
        const photon::dvec3 w = photon::reflect(photon::dvec3(r.direction()), photon::dvec3(h->normal));
        const auto g = scene.closest_hit(photon::ray_t(photon::spawn_origin(*h, w), w));
        return g && scene.material_at(*g).name == "white" && std::fabs(double(g->point.y) - under_glass.y) < 1e-6 &&
               glm::length(photon::dvec3(g->point) - under_glass) < reach;
    };
    std::vector<std::size_t> region;
    for (int row = 0; row < view.height; ++row)
        for (int column = 0; column < view.width; ++column) {
            const int j = view.height - 1 - row;
            bool all = true;
            for (const auto& [u, v] : {std::pair{0.5, 0.5}, {0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}}) {
                const bool corner = u != 0.5 || v != 0.5;
                if (corner && !whole_pixel) continue;
                all = all && lands(view.pixel_ray(column, j, u, v));
            }
            if (all) region.push_back(std::size_t(row) * std::size_t(view.width) + std::size_t(column));
        }
    return region;
}

} // namespace photon_test
