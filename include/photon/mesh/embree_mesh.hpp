#pragma once
/// \file
/// `embree_mesh`: a triangle mesh traced by Intel Embree 3 (`rtcIntersect1`, single precision), a
/// drop-in for `photon::mesh` in a scene type: `scene<sphere, plane, embree_mesh>` loads `mesh`
/// blocks and traces them as `scene<sphere, plane, mesh>` does. Link `photon::embree` (built only
/// where CMake finds Embree 3); this is the only header of photon that includes Embree.
///
/// What it shares with `triangle_mesh<double>`, which it wraps: the kept triangles (degenerate
/// faces skipped, inside-out closed meshes flipped), their order, face numbers, geometric normals,
/// warnings and report. What differs is which triangle a ray finds and at what t: Embree works on
/// the vertices and the ray rounded to float (t relative error ~1e-7, and decisions near an edge
/// or at grazing incidence that differ from the exact answer: see docs/accuracy.md, "Meshes").
/// The hit point is then rebuilt in double from Embree's barycentrics on the double triangle, so
/// it lies on the surface to double rounding, and the normal is the double one.
///
/// Self-hits: a ray the tracer spawns off this mesh starts a double-precision margin above the
/// surface, far below float resolution, so Embree could hit the face it leaves again. Hits
/// closer than `self_hit_margin` float roundings of the scene's scale (|origin| plus the largest
/// vertex coordinate), divided by |direction|, are therefore not reported.
#include <photon/mesh/loader.hpp>
#include <photon/mesh/triangle_mesh.hpp>

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace photon {

/// How the Embree scene is made.
struct embree_options {
    std::string device_config = "threads=1"; ///< `rtcNewDevice`'s configuration (build threads)
    bool robust = false;                     ///< `RTC_SCENE_FLAG_ROBUST` (slower, fewer misses)
    float self_hit_margin = 64.0f;           ///< nearest t reported, in float roundings of the scale
};

/// A triangle mesh intersected by Embree 3 in float; the `photon::shape` interface in double.
class embree_mesh {
public:
    using scalar = double;

    /// An empty mesh (hits nothing).
    embree_mesh() : embree_mesh(triangle_mesh<double>{}) {}

    /// Traces `mesh`'s kept triangles with Embree (throws std::runtime_error when Embree cannot
    /// make its device or scene).
    explicit embree_mesh(const triangle_mesh<double>& mesh, const embree_options& options = {})
        : mesh_(mesh), embree_(std::make_shared<const handles>(mesh, options)),
          margin_(double(options.self_hit_margin) * double(std::numeric_limits<float>::epsilon())) {
        const aabb<double> b = mesh.bounds();
        if (!b.empty()) scale_ = std::fmax(max_abs_component(b.lo), max_abs_component(b.hi));
    }

    /// Builds the mesh (as `triangle_mesh<double>` does) and its Embree scene.
    explicit embree_mesh(const indexed_mesh<double>& mesh, const embree_options& options = {})
        : embree_mesh(triangle_mesh<double>(mesh), options) {}

    /// The nearest hit with t_min < t < t_max, if any (the `photon::shape` interface).
    [[nodiscard]] std::optional<surface_hit<double>> intersect(const ray_t& ray, double t_min,
                                                               double t_max) const noexcept {
        if (auto h = closest_hit(ray, t_min, t_max)) return static_cast<surface_hit<double>&>(*h);
        return std::nullopt;
    }

    /// The nearest hit Embree finds with t_min < t < t_max, with its face.
    [[nodiscard]] std::optional<mesh_hit<double>> closest_hit(const ray_t& ray, double t_min,
                                                              double t_max) const noexcept {
        const dvec3& o = ray.origin();
        const dvec3& d = ray.direction();
        const double length = glm::length(d);
        if (!(length > 0.0) || mesh_.size() == 0) return std::nullopt;
        const double near = std::fmax(t_min, margin_ * (max_abs_component(o) + scale_) / length);
        if (!(near < t_max)) return std::nullopt;
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rh{};
        rh.ray.org_x = float(o.x);
        rh.ray.org_y = float(o.y);
        rh.ray.org_z = float(o.z);
        rh.ray.dir_x = float(d.x);
        rh.ray.dir_y = float(d.y);
        rh.ray.dir_z = float(d.z);
        rh.ray.tnear = float(near);
        rh.ray.tfar = t_max >= double(std::numeric_limits<float>::max())
                          ? std::numeric_limits<float>::infinity()
                          : float(t_max);
        rh.ray.mask = ~0u;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(embree_->scene, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
        const double t = rh.ray.tfar;
        // The float interval rounds the double one: keep the contract t_min < t < t_max.
        if (!(t > t_min) || !(t < t_max)) return std::nullopt;
        const double u = rh.hit.u, v = rh.hit.v; // Embree's weights of v1 and v2
        return mesh_.hit_on(rh.hit.primID, triangle_hit<double>{t, {1.0 - u - v, u, v}});
    }

    /// Number of triangles kept.
    [[nodiscard]] std::size_t size() const noexcept { return mesh_.size(); }
    /// The kept triangles (in the order of `triangle_mesh`).
    [[nodiscard]] const std::vector<basic_triangle<double>>& triangles() const noexcept {
        return mesh_.triangles();
    }
    /// What the build found (degenerate faces, closedness, orientation).
    [[nodiscard]] const mesh_report& report() const noexcept { return mesh_.report(); }
    /// The bounding box of the kept triangles.
    [[nodiscard]] aabb<double> bounds() const noexcept { return mesh_.bounds(); }
    /// The double-precision mesh it traces (photon's own BVH over the same triangles).
    [[nodiscard]] const triangle_mesh<double>& source() const noexcept { return mesh_; }
    /// Embree's committed scene (for callers of Embree's own API, e.g. a benchmark of the raw call).
    [[nodiscard]] RTCScene rtc_scene() const noexcept { return embree_->scene; }
    /// Warnings about this mesh, each `file:line:column: warning: ...` (set by the loader).
    [[nodiscard]] const std::vector<std::string>& warnings() const noexcept {
        return mesh_.warnings();
    }

private:
    // The device and the committed scene, released together; shared by copies.
    struct handles {
        RTCDevice device = nullptr;
        RTCScene scene = nullptr;

        handles(const triangle_mesh<double>& mesh, const embree_options& options) {
            device = rtcNewDevice(options.device_config.c_str());
            if (!device) throw std::runtime_error("embree: rtcNewDevice failed");
            scene = rtcNewScene(device);
            rtcSetSceneFlags(scene, options.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
            const auto& tris = mesh.triangles();
            if (!tris.empty()) {
                RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
                // Unshared vertices (3 per triangle): the triangle_mesh keeps no index buffer,
                // and a shared vertex rounds to the same float either way.
                auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
                    g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                    3 * tris.size()));
                auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
                    g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                    tris.size()));
                if (!v || !index) {
                    rtcReleaseGeometry(g);
                    release();
                    throw std::runtime_error("embree: cannot allocate the mesh's buffers");
                }
                for (std::size_t i = 0; i < tris.size(); ++i)
                    for (int k = 0; k < 3; ++k) {
                        const dvec3& p = k == 0 ? tris[i].v0 : k == 1 ? tris[i].v1 : tris[i].v2;
                        const std::size_t j = 3 * i + std::size_t(k);
                        v[3 * j] = float(p.x);
                        v[3 * j + 1] = float(p.y);
                        v[3 * j + 2] = float(p.z);
                        index[j] = unsigned(j);
                    }
                rtcCommitGeometry(g);
                rtcAttachGeometry(scene, g);
                rtcReleaseGeometry(g);
            }
            rtcCommitScene(scene);
            if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
                release();
                throw std::runtime_error("embree: the scene could not be built");
            }
        }
        handles(const handles&) = delete;
        handles& operator=(const handles&) = delete;
        ~handles() { release(); }

        void release() noexcept {
            if (scene) rtcReleaseScene(scene);
            if (device) rtcReleaseDevice(device);
            scene = nullptr;
            device = nullptr;
        }
    };

    triangle_mesh<double> mesh_;
    std::shared_ptr<const handles> embree_;
    double margin_;
    double scale_ = 0.0;
};

static_assert(shape<embree_mesh>, "photon::embree_mesh must model photon::shape");

/// Embree meshes come from `mesh` blocks, read and placed as `triangle_mesh`'s are.
template <>
struct shape_loader<embree_mesh> {
    using description = shape_loader<triangle_mesh<double>>::description;
    static constexpr std::string_view kind = shape_loader<triangle_mesh<double>>::kind;
    static embree_mesh load(const description& g, const object_header& d) {
        return embree_mesh(shape_loader<triangle_mesh<double>>::load(g, d));
    }
};

} // namespace photon
