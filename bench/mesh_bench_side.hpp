#pragma once
// mesh-bench's second column (and mesh-accuracy's Embree rows): another backend casting the same rays over the same triangles
// (Embree where photon::embree is built, nothing otherwise), behind a batch call so that the
// benchmark's own translation unit never includes Embree and no per-ray call crosses units.
#include <photon/mesh/mesh.hpp>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace bench {

/// A backend over one mesh.
class mesh_side {
public:
    virtual ~mesh_side() = default;
    /// Its name in the table.
    [[nodiscard]] virtual std::string name() const = 0;
    /// The closest hit's t of every ray in (0, inf), or -1 for a miss, into `t`.
    virtual void cast(std::span<const photon::ray_t> rays, std::vector<double>& t) const = 0;
};

/// Embree 3 (float, rtcIntersect1, one build thread) over m's triangles, or null when built
/// without Embree. `robust`: RTC_SCENE_FLAG_ROBUST. `raw`: Embree's own call with tnear 0 (the
/// speed figure); otherwise photon::embree_mesh::closest_hit (what a user of the backend gets).
std::unique_ptr<mesh_side> make_embree_side(const photon::mesh& m, bool robust = false,
                                            bool raw = true);

} // namespace bench
