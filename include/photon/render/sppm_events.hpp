#pragma once
/// \file
/// `sppm_events<Bsdf>`: SPPM's photon path as an event policy over the one walk (walk.hpp;
/// rendering-notes, "Progressive photon mapping"). At every event from bounce 1 on (bounce 0, the
/// light's direct hit, is the shadow rays' Ld) on a surface with a diffuse lobe, the photon is
/// splatted into each visible point whose radius covers the hit: the splat (pixel, f Phi, where f
/// is the visible point's diffuse f from its w_o to w_i = -direction) is appended to the sink, the
/// batch's splat log, which the renderer merges into the pixels in batch order. Nothing is stored
/// for later lookups: no photon map. Then the photon goes on by the BSDF (importance transport)
/// until Russian roulette absorbs it, as jensen_events' global pass does.
/// Conventions (path_event.hpp): the photon's direction points into the surface; normals are the
/// shapes' own, unflipped; the BSDF finds the side.
#include <photon/math/vec.hpp>
#include <photon/random/uniform_random_source.hpp>
#include <photon/render/hash_grid.hpp>
#include <photon/scene/material.hpp>
#include <photon/trace/bsdf_policy.hpp>
#include <photon/trace/jensen_events.hpp>
#include <photon/trace/batch_sharing.hpp>
#include <photon/trace/path_event.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace photon {

/// A camera path's first diffuse vertex in one SPPM iteration.
struct visible_point {
    dvec3 position{0.0};           ///< the vertex
    dvec3 normal{0.0};             ///< the shape's unit normal there (unflipped)
    dvec3 wo{0.0};                 ///< unit, toward the previous vertex (the viewer)
    dvec3 beta{0.0};               ///< the camera path's throughput to here
    double error_scale = 0.0;      ///< the hit's rounding magnitude (surface_hit::error_scale)
    const material* mat = nullptr; ///< its material; nullptr: the pixel has no visible point
};

/// What a photon's splat reads of a visible point: one cache line (the grid tests the distance on
/// its own copy of the position and radius). Its material is named twice: by address, for the
/// process that found it, and by index into the scene's materials, for processes that read the
/// point where its owner wrote it, in memory they share (their addresses differ).
struct alignas(64) splat_point {
    /// `material_index` of a point without a visible point.
    static constexpr std::uint32_t none = 0xffff'ffffu;
    dvec3 normal{0.0};             ///< the visible point's unit normal (unflipped)
    dvec3 wo{0.0};                 ///< unit, toward the viewer
    const material* mat = nullptr; ///< its material, in the finding process; nullptr: no visible point
    std::uint32_t material_index = none; ///< its material's index in the scene's materials (`none`: none, or not known)
};

/// One photon's contribution to one pixel: f Phi (without the pixel's beta) and a count of 1.
struct sppm_splat {
    std::uint32_t pixel = 0; ///< row-major pixel index
    dvec3 value{0.0};        ///< f(wo, wi) Phi_photon
};

/// A batch's splat log cut into pixel ranges: part t of T holds, in photon order, the splats of the
/// pixels [share_begin(n, t, T), share_begin(n, t + 1, T)) (or of given bounds), so T threads (or
/// the owners of a sharded run's pixels) can each take one part of every log, in batch order: each
/// pixel gets its splats in photon order, and no thread reads another's splats. A
/// `record_sink<sppm_splat>`.
class sppm_split_log {
public:
    /// An empty log (one part, no pixels).
    sppm_split_log() : parts_(1), bounds_{0, 0} {}
    /// An empty log of `pixels` pixels in `parts` ranges (at least 1).
    sppm_split_log(std::size_t pixels, unsigned parts) : parts_(std::max(1u, parts)), bounds_(parts_.size() + 1) {
        for (std::size_t t = 0; t < bounds_.size(); ++t) bounds_[t] = share_begin(pixels, unsigned(t), unsigned(parts_.size()));
    }
    /// An empty log whose part t holds the pixels [bounds[t], bounds[t + 1]) (increasing; at least
    /// two bounds, else one part; a pixel past the last bound goes to the last part).
    explicit sppm_split_log(std::vector<std::size_t> bounds)
        : parts_(std::max<std::size_t>(bounds.size(), 2) - 1), bounds_(std::move(bounds)) {
        if (bounds_.size() < 2) bounds_.assign(2, 0);
    }
    /// Appends a splat to its pixel's part.
    void push_back(const sppm_splat& s) {
        // The interior bounds at or below the pixel: its part.
        const auto t = std::upper_bound(bounds_.begin() + 1, bounds_.end() - 1, std::size_t(s.pixel)) - (bounds_.begin() + 1);
        parts_[std::size_t(t)].splats.push_back(s);
    }
    /// Empties every part (their memory is kept for the next batch).
    void clear() noexcept {
        for (auto& p : parts_) p.splats.clear();
    }
    /// How many parts.
    [[nodiscard]] std::size_t parts() const noexcept { return parts_.size(); }
    /// Part t's splats, in photon order.
    [[nodiscard]] const std::vector<sppm_splat>& part(std::size_t t) const noexcept { return parts_[t].splats; }
    /// The splats of every part.
    [[nodiscard]] std::size_t size() const noexcept {
        std::size_t n = 0;
        for (const auto& p : parts_) n += p.splats.size();
        return n;
    }

private:
    // A part a cache line: the threads trace neighbouring batches' logs at once, and a part's end
    // pointer, written at every splat, must not share a line with another log's.
    struct alignas(64) part_log {
        std::vector<sppm_splat> splats;
    };
    std::vector<part_log> parts_;
    std::vector<std::size_t> bounds_; // part t: [bounds_[t], bounds_[t + 1])
};

/// Splat into covering visible points, then scatter by the BSDF (see the file comment).
template <bsdf_policy Bsdf>
struct sppm_events {
    Bsdf bsdf{};
    const hash_grid* grid = nullptr;    ///< over the visible points, with their current radii
    const splat_point* points = nullptr; ///< one a pixel
    /// The scene's materials when `points` were written by other processes (each point's material
    /// is then read by index); nullptr: by address.
    const material* materials = nullptr;

    /// The event: splat (bounce >= 1, diffuse lobe), then scatter by the BSDF or stop.
    template <class Hit, uniform_random_source Rng, record_sink<sppm_splat> Sink>
    [[nodiscard]] event_step at_event(const path_event<Hit>& e, Rng& rng, Sink& out) const {
        const dvec3 n(e.hit.normal);
        const dvec3 u = e.photon.direction();
        const dvec3 x(e.hit.point);
        if (!is_finite(x) || !is_finite(e.photon.power())) return event_step::stop(path_end::non_finite);
        if (e.path.bounce >= 1 && bsdf.has_diffuse(e.material)) {
            grid->covering(x, [&](std::uint32_t i) {
                const splat_point& vp = points[i];
                const dvec3 f = bsdf.f(materials ? materials[vp.material_index] : *vp.mat, vp.wo, -u, vp.normal);
                if (!(mean(f) > 0.0)) return; // the photon arrived on the other side
                out.push_back(sppm_splat{i, f * dvec3(e.photon.power())});
            });
        }
        const double u_lobe = rng.uniform();
        const glm::dvec2 u_dir{rng.uniform(), rng.uniform()};
        const auto s = bsdf.sample(e.material, -u, n, u_lobe, u_dir, transport_mode::importance);
        if (!s) return event_step::stop(path_end::absorbed);
        return event_step::scatter(s->wi, dvec3(e.photon.power()) * s->weight, scatter_kind_of(s->lobe));
    }
};

} // namespace photon
