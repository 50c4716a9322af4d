// mesh-bench's Embree column: Embree 3's own rtcIntersect1 (float, default scene flags, one build
// thread) over the scene photon::embree_mesh builds from the same kept triangles as photon's BVH.
// The raw call, not embree_mesh::closest_hit: the figure is Embree's, without photon's wrapper
// (double-to-float conversion, self-hit margin, the double hit point), which costs ~10-20 ns.
#include "mesh_bench_side.hpp"

#include <photon/mesh/embree_mesh.hpp>

namespace {

class embree_side final : public bench::mesh_side {
public:
    embree_side(const photon::mesh& m, bool robust, bool raw)
        : mesh_(m, photon::embree_options{.robust = robust}), robust_(robust), raw_(raw) {}
    [[nodiscard]] std::string name() const override {
        return robust_ ? "Embree 3 robust (float)" : "Embree 3 (float)";
    }
    void cast(std::span<const photon::ray_t> rays, std::vector<double>& t) const override {
        t.resize(rays.size());
        if (!raw_) {
            const double inf = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < rays.size(); ++i) {
                const auto h = mesh_.closest_hit(rays[i], 0.0, inf);
                t[i] = h ? h->t : -1.0;
            }
            return;
        }
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const auto& o = rays[i].origin();
            const auto& d = rays[i].direction();
            RTCRayHit rh{};
            rh.ray.org_x = float(o.x);
            rh.ray.org_y = float(o.y);
            rh.ray.org_z = float(o.z);
            rh.ray.dir_x = float(d.x);
            rh.ray.dir_y = float(d.y);
            rh.ray.dir_z = float(d.z);
            rh.ray.tnear = 0.0f;
            rh.ray.tfar = std::numeric_limits<float>::infinity();
            rh.ray.mask = ~0u;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(mesh_.rtc_scene(), &context, &rh);
            t[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1.0 : double(rh.ray.tfar);
        }
    }

private:
    photon::embree_mesh mesh_;
    bool robust_, raw_;
};

} // namespace

std::unique_ptr<bench::mesh_side> bench::make_embree_side(const photon::mesh& m, bool robust,
                                                          bool raw) {
    return std::make_unique<embree_side>(m, robust, raw);
}
