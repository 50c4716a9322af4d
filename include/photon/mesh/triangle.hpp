#pragma once
/// \file
/// The watertight ray-triangle test of Woop, Benthin and Wald, "Watertight Ray/Triangle
/// Intersection", JCGT 2(1), 2013.
///
/// Conventions: a triangle (v0, v1, v2) faces the side from which its vertices are seen
/// counter-clockwise; its geometric normal is `normalize(cross(v1 - v0, v2 - v0))`. The test is
/// two-sided (no back-face culling: a photon leaving a glass mesh hits faces from behind).
///
/// Why it is watertight: the ray is moved to the origin and sheared so that it runs along +z; the
/// three vertices are transformed once each, and each edge function is a 2-D cross product of
/// two transformed vertices. Two triangles that share an edge compute that edge's function from
/// the same two transformed vertices, so they agree on its sign: a ray cannot slip between them.
/// Edge values of exactly 0 count as inside, so a ray through an edge or a vertex hits every
/// triangle there. Two additions to the paper:
/// - each edge function is evaluated as (P x Q - Q x P) / 2, which is P x Q when products are
///   rounded one by one, and stays exactly antisymmetric (`e(P, Q) == -e(Q, P)` bit for bit) when
///   the compiler fuses `a*b - c*d` into an FMA (-ffp-contract=fast with -march=native); a plain
///   P x Q would then lose the antisymmetry the argument relies on;
/// - for float, an edge value of exactly 0 is recomputed in double, where the products are exact
///   (the paper's fallback); for double there is no wider exact type, and 0 stays "inside".
#include <photon/math/ray.hpp>

#include <array>
#include <cmath>
#include <concepts>
#include <optional>
#include <type_traits>

namespace photon {

/// Three vertices, counter-clockwise seen from the side the normal points to.
template <std::floating_point T>
struct basic_triangle {
    vec3<T> v0, v1, v2;

    /// cross(v1 - v0, v2 - v0): twice the area times the unit geometric normal.
    [[nodiscard]] constexpr vec3<T> area_vector() const noexcept {
        return glm::cross(v1 - v0, v2 - v0);
    }
};

/// Where a ray meets a triangle: the ray parameter and the barycentric weights of v0, v1, v2
/// (each in [0, 1], summing to 1 up to rounding).
template <std::floating_point T>
struct triangle_hit {
    T t;
    std::array<T, 3> barycentric;

    /// The hit point as the weighted vertices: on the triangle, unlike `origin + t * direction`.
    [[nodiscard]] constexpr vec3<T> point_on(const basic_triangle<T>& tri) const noexcept {
        return barycentric[0] * tri.v0 + barycentric[1] * tri.v1 + barycentric[2] * tri.v2;
    }
};

/// The per-ray part of the watertight test: the axis the ray is most aligned with becomes z, and
/// the shear that maps the direction onto +z. Build it once per ray, test many triangles.
template <std::floating_point T>
class watertight_ray {
public:
    /// Precomputes the permutation and shear of `ray` (its direction must not be zero).
    explicit watertight_ray(const basic_ray<T>& ray) noexcept {
        const std::array<T, 3> d{ray.direction().x, ray.direction().y, ray.direction().z};
        const std::array<T, 3> a{std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2])};
        kz_ = a[0] > a[1] ? (a[0] > a[2] ? 0 : 2) : (a[1] > a[2] ? 1 : 2);
        kx_ = (kz_ + 1) % 3;
        ky_ = (kx_ + 1) % 3;
        // Swapping x and y when the z direction is negative keeps the winding, hence the sign
        // of the edge functions, the same for every ray (paper, listing 1).
        if (d[kz_] < T(0)) std::swap(kx_, ky_);
        const T* o = &ray.origin().x;
        o_[0] = o[kx_];
        o_[1] = o[ky_];
        o_[2] = o[kz_];
        shear_x_ = d[kx_] / d[kz_];
        shear_y_ = d[ky_] / d[kz_];
        shear_z_ = T(1) / d[kz_];
    }

    /// A hit found but not finished: t and the scaled barycentrics with their sum (the
    /// divisions that make barycentrics are left to `finish`, done for the nearest hit only).
    struct candidate {
        T t, u, v, w, det;
    };

    /// The hit with t_min < t < t_max, if any.
    [[nodiscard]] std::optional<triangle_hit<T>> intersect(const basic_triangle<T>& tri, T t_min,
                                                           T t_max) const noexcept {
        if (const auto c = find(tri, t_min, t_max)) return finish(*c);
        return std::nullopt;
    }

    /// The hit's t with t_min < t < t_max, if any, with what `finish` needs (the same t as
    /// `intersect`'s: a closest-hit loop keeps the nearest candidate and finishes it alone).
    [[nodiscard]] std::optional<candidate> find(const basic_triangle<T>& tri, T t_min,
                                                T t_max) const noexcept {
        // Vertices relative to the origin, in the ray's permuted axes (read through pointers:
        // GLM's operator[] is a switch).
        const T *pa = &tri.v0.x, *pb = &tri.v1.x, *pc = &tri.v2.x;
        const T a[3] = {pa[kx_] - o_[0], pa[ky_] - o_[1], pa[kz_] - o_[2]};
        const T b[3] = {pb[kx_] - o_[0], pb[ky_] - o_[1], pb[kz_] - o_[2]};
        const T c[3] = {pc[kx_] - o_[0], pc[ky_] - o_[1], pc[kz_] - o_[2]};
        // Shear and scale the vertices so the ray runs along +z from the origin (paper eq. 4).
        const T ax = a[0] - shear_x_ * a[2], ay = a[1] - shear_y_ * a[2];
        const T bx = b[0] - shear_x_ * b[2], by = b[1] - shear_y_ * b[2];
        const T cx = c[0] - shear_x_ * c[2], cy = c[1] - shear_y_ * c[2];
        // Scaled barycentrics: U weighs v0 (edge v1 v2), V weighs v1, W weighs v2.
        T u = edge(cx, cy, bx, by);
        T v = edge(ax, ay, cx, cy);
        T w = edge(bx, by, ax, ay);
        if constexpr (std::is_same_v<T, float>) {
            if (u == 0.0f || v == 0.0f || w == 0.0f) {
                u = static_cast<float>(edge<double>(cx, cy, bx, by));
                v = static_cast<float>(edge<double>(ax, ay, cx, cy));
                w = static_cast<float>(edge<double>(bx, by, ax, ay));
            }
        }
        // Inside when no edge function has a sign opposite to another (two-sided test). Bitwise
        // operators: no branch per comparison (their signs are unpredictable).
        const bool negative = (u < T(0)) | (v < T(0)) | (w < T(0));
        const bool positive = (u > T(0)) | (v > T(0)) | (w > T(0));
        if (negative & positive) return std::nullopt;
        const T det = u + v + w;
        if (det == T(0)) return std::nullopt; // the ray lies in the triangle's plane
        const T az = shear_z_ * a[2], bz = shear_z_ * b[2], cz = shear_z_ * c[2];
        const T t = (u * az + v * bz + w * cz) / det;
        if (!(t > t_min) || !(t < t_max)) return std::nullopt;
        return candidate{t, u, v, w, det};
    }

    /// `find` on two triangles against the same t_max, the double lanes of one SSE2 register
    /// doing exactly `find`'s operations in `find`'s order (so the same candidates, bit for bit,
    /// where the compiler fuses no multiply-add: builds without -march), or `find` twice.
    void find_pair(const basic_triangle<T>& t0, const basic_triangle<T>& t1, T t_min, T t_max,
                   std::optional<candidate>& c0, std::optional<candidate>& c1) const noexcept {
#if defined(__GNUC__)
        if constexpr (std::is_same_v<T, double>) {
            typedef double double2 __attribute__((vector_size(16)));
            const T *pa0 = &t0.v0.x, *pb0 = &t0.v1.x, *pc0 = &t0.v2.x;
            const T *pa1 = &t1.v0.x, *pb1 = &t1.v1.x, *pc1 = &t1.v2.x;
            const double2 a0 = double2{pa0[kx_], pa1[kx_]} - o_[0];
            const double2 a1 = double2{pa0[ky_], pa1[ky_]} - o_[1];
            const double2 a2 = double2{pa0[kz_], pa1[kz_]} - o_[2];
            const double2 b0 = double2{pb0[kx_], pb1[kx_]} - o_[0];
            const double2 b1 = double2{pb0[ky_], pb1[ky_]} - o_[1];
            const double2 b2 = double2{pb0[kz_], pb1[kz_]} - o_[2];
            const double2 c0v = double2{pc0[kx_], pc1[kx_]} - o_[0];
            const double2 c1v = double2{pc0[ky_], pc1[ky_]} - o_[1];
            const double2 c2v = double2{pc0[kz_], pc1[kz_]} - o_[2];
            const double2 ax = a0 - shear_x_ * a2, ay = a1 - shear_y_ * a2;
            const double2 bx = b0 - shear_x_ * b2, by = b1 - shear_y_ * b2;
            const double2 cx = c0v - shear_x_ * c2v, cy = c1v - shear_y_ * c2v;
            const auto edge2 = [](double2 px, double2 py, double2 qx, double2 qy) {
                const double2 pq = px * qy - py * qx;
                const double2 qp = qx * py - qy * px;
                return 0.5 * (pq - qp);
            };
            const double2 u = edge2(cx, cy, bx, by);
            const double2 v = edge2(ax, ay, cx, cy);
            const double2 w = edge2(bx, by, ax, ay);
            const auto negative = (u < 0.0) | (v < 0.0) | (w < 0.0);
            const auto positive = (u > 0.0) | (v > 0.0) | (w > 0.0);
            const auto outside = negative & positive;
            if (outside[0] && outside[1]) {
                c0.reset();
                c1.reset();
                return;
            }
            const double2 det = u + v + w;
            const double2 az = shear_z_ * a2, bz = shear_z_ * b2, cz = shear_z_ * c2v;
            const double2 t = (u * az + v * bz + w * cz) / det;
            const auto valid = ~outside & (det != 0.0) & (t > t_min) & (t < t_max);
            if (valid[0]) c0 = candidate{t[0], u[0], v[0], w[0], det[0]};
            else c0.reset();
            if (valid[1]) c1 = candidate{t[1], u[1], v[1], w[1], det[1]};
            else c1.reset();
            return;
        }
#endif
        c0 = find(t0, t_min, t_max);
        c1 = find(t1, t_min, t_max);
    }

    /// The hit of a candidate: its t, and the barycentrics as the scaled ones over their sum.
    [[nodiscard]] static triangle_hit<T> finish(const candidate& c) noexcept {
        return {c.t, {c.u / c.det, c.v / c.det, c.w / c.det}};
    }

private:
    /// The 2-D cross product p x q as (p x q - q x p) / 2: equal to p x q when products are
    /// rounded one by one, and exactly antisymmetric (edge(p, q) == -edge(q, p)) even when the
    /// compiler fuses one product of each difference into an FMA.
    template <class U>
    [[nodiscard]] static U edge(U px, U py, U qx, U qy) noexcept {
        const U pq = px * qy - py * qx;
        const U qp = qx * py - qy * px;
        return U(0.5) * (pq - qp);
    }

    T o_[3] = {0, 0, 0}; // the origin in the permuted axes (kx, ky, kz)
    std::size_t kx_ = 0, ky_ = 1, kz_ = 2;
    T shear_x_ = 0, shear_y_ = 0, shear_z_ = 1;
};

/// One ray against one triangle (builds the per-ray part each call; for many triangles build a
/// `watertight_ray` once).
template <std::floating_point T>
[[nodiscard]] std::optional<triangle_hit<T>> intersect_triangle(const basic_ray<T>& ray,
                                                       const basic_triangle<T>& tri, T t_min,
                                                       T t_max) noexcept {
    return watertight_ray<T>(ray).intersect(tri, t_min, t_max);
}

} // namespace photon
