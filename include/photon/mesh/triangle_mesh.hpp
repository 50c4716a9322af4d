#pragma once
/// \file
/// `triangle_mesh<T>`: a `photon::shape` made of triangles, intersected through a binned-SAH BVH
/// (built once, when the mesh is made, then collapsed to the 8-wide float-box tree of
/// wide_bvh.hpp that rays traverse) with the watertight ray-triangle test, two triangles at a time.
///
/// Normals are geometric, the normal of the hit triangle, never interpolated from the vertices.
/// The tracer decides entering or leaving a transparent object from the sign of u.N, and a closed
/// refracting mesh needs that answer to be the same everywhere on a face and consistent between
/// neighbouring faces. An interpolated normal can point away from the face's own side near a
/// silhouette (u.N_shading and u.N_geometric of opposite signs), so a photon would be bent as if
/// it were leaving while it enters; the glass would then have no consistent inside.
///
/// Orientation: counter-clockwise faces point outward. A mesh that is closed (every edge shared
/// by exactly two faces, in opposite directions) but encloses a negative volume is inside out: its
/// faces are reversed so that its normals point outward, and a note says so.
/// Degenerate triangles (repeated or non-finite vertices, zero area) are skipped and counted.
///
/// Copies share the built data (a `shared_ptr` to const), so a scene may copy meshes freely.
#include <photon/mesh/bvh.hpp>
#include <photon/mesh/indexed_mesh.hpp>
#include <photon/mesh/triangle.hpp>
#include <photon/mesh/wide_bvh.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/shape.hpp>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace photon {

/// A mesh hit: the surface hit plus which face of the input it is (its index in
/// `indexed_mesh::triangles`) and the barycentric weights of the vertices of the hit triangle as
/// `triangles()` stores it (reversed from the input when the mesh was flipped).
template <std::floating_point T>
struct mesh_hit : surface_hit<T> {
    std::uint32_t face;
    std::array<T, 3> barycentric;
};

/// What building the mesh found out about its input.
struct mesh_report {
    std::size_t dropped_faces = 0;        ///< faces the reader dropped (`indexed_mesh::dropped_faces`)
    std::size_t input_triangles = 0;      ///< triangles given
    std::size_t degenerate_triangles = 0; ///< of those, skipped (repeated vertex, zero area, NaN)
    bool closed = false;                  ///< every edge has exactly two faces, oriented alike
    bool flipped = false;                 ///< closed and inside out: every face was reversed
};

/// A triangle mesh of scalar type T.
template <std::floating_point T>
class triangle_mesh {
public:
    using scalar = T;
    using triangle_type = basic_triangle<T>;

    /// An empty mesh (hits nothing).
    triangle_mesh() : data_(std::make_shared<const data>()) {}

    /// Builds the mesh and its BVH from vertices and index triangles.
    explicit triangle_mesh(const indexed_mesh<T>& mesh, const bvh_options& options = {})
        : data_(std::make_shared<const data>(mesh, options)) {}

    /// The nearest hit with t_min < t < t_max, if any (the `photon::shape` interface). Reads only
    /// the hit triangle (its normal is recomputed from it, as `normals()` holds it): no other
    /// array is touched, which on a large mesh saves cache misses per ray.
    [[nodiscard]] std::optional<surface_hit<T>> intersect(const basic_ray<T>& ray, T t_min,
                                                          T t_max) const noexcept {
        std::uint32_t index = 0;
        const auto c = nearest(ray, t_min, t_max, index);
        if (!c) return std::nullopt;
        const triangle_type& tri = data_->triangles[index];
        return surface_of(watertight_ray<T>::finish(*c), tri, unit_normal(tri));
    }

    /// The nearest hit with t_min < t < t_max through the BVH, with its face.
    [[nodiscard]] std::optional<mesh_hit<T>> closest_hit(const basic_ray<T>& ray, T t_min,
                                                         T t_max) const noexcept {
        std::uint32_t index = 0;
        const auto c = nearest(ray, t_min, t_max, index);
        if (!c) return std::nullopt;
        return make_hit(watertight_ray<T>::finish(*c), index);
    }

    /// The same query by testing every triangle in input order: the oracle for the BVH.
    [[nodiscard]] std::optional<mesh_hit<T>> closest_hit_brute_force(const basic_ray<T>& ray,
                                                                     T t_min,
                                                                     T t_max) const noexcept {
        if (ray.direction() == vec3<T>(T(0))) return std::nullopt;
        const data& d = *data_;
        const watertight_ray<T> wray(ray);
        std::optional<typename watertight_ray<T>::candidate> best;
        std::uint32_t best_index = 0;
        nearest_in(wray, 0, static_cast<std::uint32_t>(d.triangles.size()), t_min, t_max, best,
                   best_index);
        if (!best) return std::nullopt;
        return make_hit(watertight_ray<T>::finish(*best), best_index);
    }

    /// The hit on `triangles()[index]` at h (what `closest_hit` returns for it): for other
    /// backends (photon/mesh/embree_mesh.hpp) that find the triangle themselves.
    [[nodiscard]] mesh_hit<T> hit_on(std::uint32_t index, const triangle_hit<T>& h) const noexcept {
        return make_hit(h, index);
    }

    /// Number of triangles kept.
    [[nodiscard]] std::size_t size() const noexcept { return data_->triangles.size(); }
    /// The kept triangles (in BVH leaf order) and their unit normals.
    [[nodiscard]] const std::vector<triangle_type>& triangles() const noexcept {
        return data_->triangles;
    }
    /// Unit geometric normal of `triangles()[i]`.
    [[nodiscard]] const std::vector<vec3<T>>& normals() const noexcept { return data_->normals; }
    /// What the build found (degenerate faces, closedness, orientation).
    [[nodiscard]] const mesh_report& report() const noexcept { return data_->report; }
    /// The bounding box of the kept triangles.
    [[nodiscard]] aabb<T> bounds() const noexcept {
        return data_->tree.nodes().empty() ? aabb<T>{} : data_->tree.nodes().front().box;
    }
    /// The BVH (for statistics and benchmarks).
    [[nodiscard]] const bvh<T>& tree() const noexcept { return data_->tree; }
    /// The 4-wide BVH collapsed from it, which `closest_hit` traverses.
    [[nodiscard]] const wide_bvh<T>& wide_tree() const noexcept { return data_->wide; }

    /// Warnings about this mesh, each `file:line:column: warning: ...` (set by the loader).
    [[nodiscard]] const std::vector<std::string>& warnings() const noexcept { return warnings_; }
    /// Replaces the warnings.
    void set_warnings(std::vector<std::string> w) { warnings_ = std::move(w); }

private:
    struct data {
        std::vector<triangle_type> triangles; // BVH leaf order
        std::vector<vec3<T>> normals;
        std::vector<std::uint32_t> faces; // index in the input
        bvh<T> tree;      // the binary SAH tree, as built
        wide_bvh<T> wide; // the same, 4 children a node, float boxes: what rays traverse
        mesh_report report;

        data() = default;
        data(const indexed_mesh<T>& mesh, const bvh_options& options) {
            report.dropped_faces = mesh.dropped_faces;
            report.input_triangles = mesh.triangles.size();
            std::vector<std::array<std::uint32_t, 3>> kept;
            std::vector<std::uint32_t> kept_face;
            kept.reserve(mesh.triangles.size());
            for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
                if (degenerate(mesh, mesh.triangles[f])) {
                    ++report.degenerate_triangles;
                    continue;
                }
                kept.push_back(mesh.triangles[f]);
                kept_face.push_back(static_cast<std::uint32_t>(f));
            }
            report.closed = closed(kept);
            if (report.closed && signed_volume(mesh, kept) < T(0)) {
                report.flipped = true;
                for (auto& tri : kept) std::swap(tri[1], tri[2]);
            }
            std::vector<aabb<T>> boxes(kept.size());
            for (std::size_t i = 0; i < kept.size(); ++i)
                for (const auto v : kept[i]) boxes[i].extend(mesh.vertices[v]);
            tree = bvh<T>(boxes, options);
            wide = wide_bvh<T>(tree);
            triangles.reserve(kept.size());
            normals.reserve(kept.size());
            faces.reserve(kept.size());
            for (const auto i : tree.order()) {
                const auto& k = kept[i];
                const triangle_type tri{mesh.vertices[k[0]], mesh.vertices[k[1]],
                                        mesh.vertices[k[2]]};
                triangles.push_back(tri);
                normals.push_back(unit_normal(tri)); // what `intersect` recomputes
                faces.push_back(kept_face[i]);
            }
        }

        static bool degenerate(const indexed_mesh<T>& mesh,
                               const std::array<std::uint32_t, 3>& tri) noexcept {
            for (const auto v : tri)
                if (v >= mesh.vertices.size() || !is_finite(mesh.vertices[v])) return true;
            if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) return true;
            const triangle_type t{mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                  mesh.vertices[tri[2]]};
            const vec3<T> n = t.area_vector();
            const T length = glm::length(n);
            return !(length > T(0)) || !is_finite(n / length);
        }

        // Every undirected edge used exactly twice, once in each direction.
        static bool closed(const std::vector<std::array<std::uint32_t, 3>>& tris) {
            if (tris.empty()) return false;
            std::vector<std::pair<std::uint64_t, int>> edges; // (min, max) key, +1 or -1
            edges.reserve(3 * tris.size());
            for (const auto& t : tris)
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t a = t[static_cast<std::size_t>(k)];
                    const std::uint32_t b = t[static_cast<std::size_t>((k + 1) % 3)];
                    const auto key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
                    edges.emplace_back(key, a < b ? 1 : -1);
                }
            std::sort(edges.begin(), edges.end());
            for (std::size_t i = 0; i < edges.size(); i += 2) {
                if (i + 1 >= edges.size() || edges[i].first != edges[i + 1].first) return false;
                if (edges[i].second + edges[i + 1].second != 0) return false;
                if (i + 2 < edges.size() && edges[i + 2].first == edges[i].first) return false;
            }
            return true;
        }

        // Six times the enclosed volume (divergence theorem over the faces).
        static T signed_volume(const indexed_mesh<T>& mesh,
                               const std::vector<std::array<std::uint32_t, 3>>& tris) noexcept {
            // Relative to a vertex, not the origin, to keep the terms small.
            const vec3<T> o = mesh.vertices[tris.front()[0]];
            double volume = 0.0;
            for (const auto& t : tris)
                volume += double(glm::dot(mesh.vertices[t[0]] - o,
                                          glm::cross(mesh.vertices[t[1]] - o,
                                                     mesh.vertices[t[2]] - o)));
            return static_cast<T>(volume);
        }
    };

    // The nearest candidate through the BVH, and its index in `triangles()`.
    std::optional<typename watertight_ray<T>::candidate> nearest(const basic_ray<T>& ray, T t_min,
                                                                 T t_max,
                                                                 std::uint32_t& index) const noexcept {
        if (ray.direction() == vec3<T>(T(0))) return std::nullopt;
        const data& d = *data_;
        // The triangle test's per-ray part is made at the first leaf: most rays that miss the
        // mesh never reach one, and its shear costs three divisions.
        std::optional<watertight_ray<T>> wray;
        std::optional<typename watertight_ray<T>::candidate> best;
        // Always inlined: into the AVX2 traversal too (GCC would otherwise call it, leaf by leaf).
        d.wide.traverse(ray, t_min, t_max, [&](std::uint32_t first, std::uint32_t count,
                                               T t) __attribute__((always_inline)) {
            if (!wray) wray.emplace(ray);
            return nearest_in(*wray, first, first + count, t_min, t, best, index);
        }, [&](std::uint32_t first, std::uint32_t count) {
#if defined(__GNUC__)
            // A leaf's triangles are the likeliest cache misses on a large mesh (beyond a
            // core's L2 cache; on a smaller one the prefetches would only cost instructions).
            if (d.triangles.size() * sizeof(triangle_type) <= (std::size_t(512) << 10)) return;
            const char* p = reinterpret_cast<const char*>(d.triangles.data() + first);
            for (std::size_t b = 0; b < count * sizeof(triangle_type); b += 64)
                __builtin_prefetch(p + b);
#else
            (void)first, (void)count;
#endif
        });
        return best;
    }

    // The nearest of triangles [first, last) with t_min < t < t_max, two at a time, into best
    // and index when nearer than t_max; returns the new t_max. Two at a time against the same
    // t_max, then the second kept only if nearer than the first: what testing one after the
    // other, lowering t_max, keeps. An odd last triangle is paired with itself: its second
    // answer, the same t, is never nearer than its first (no scalar tail, no branch on parity).
    [[gnu::always_inline]] inline T nearest_in(
        const watertight_ray<T>& wray, std::uint32_t first, std::uint32_t last, T t_min, T t_max,
        std::optional<typename watertight_ray<T>::candidate>& best,
        std::uint32_t& index) const noexcept {
        const auto& tris = data_->triangles;
        for (std::uint32_t i = first; i < last; i += 2) {
            const std::uint32_t j = std::min(i + 1, last - 1);
            std::optional<typename watertight_ray<T>::candidate> h0, h1;
            wray.find_pair(tris[i], tris[j], t_min, t_max, h0, h1);
            if (h0) {
                t_max = h0->t;
                best = h0;
                index = i;
            }
            if (h1 && h1->t < t_max) {
                t_max = h1->t;
                best = h1;
                index = j;
            }
        }
        return t_max;
    }

    static vec3<T> unit_normal(const triangle_type& tri) noexcept {
        return glm::normalize(tri.area_vector());
    }

    // The surface hit at h on tri with the given normal.
    static surface_hit<T> surface_of(const triangle_hit<T>& h, const triangle_type& tri,
                                     const vec3<T>& normal) noexcept {
        surface_hit<T> out;
        out.t = h.t;
        out.point = h.point_on(tri);
        out.normal = normal;
        // The point is a weighted sum of the vertices: rounded relative to their size, not its own.
        out.error_scale = std::fmax(max_abs_component(tri.v0),
                                    std::fmax(max_abs_component(tri.v1), max_abs_component(tri.v2)));
        return out;
    }

    mesh_hit<T> make_hit(const triangle_hit<T>& h, std::uint32_t index) const noexcept {
        const data& d = *data_;
        mesh_hit<T> out;
        static_cast<surface_hit<T>&>(out) = surface_of(h, d.triangles[index], d.normals[index]);
        out.face = d.faces[index];
        out.barycentric = h.barycentric;
        return out;
    }

    std::shared_ptr<const data> data_;
    std::vector<std::string> warnings_;
};

static_assert(shape<triangle_mesh<double>>, "photon::triangle_mesh must model photon::shape");

} // namespace photon
