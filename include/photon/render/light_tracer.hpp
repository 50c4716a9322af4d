#pragma once
/// \file
/// `light_trace`: an unbiased reference image by light tracing (rendering-notes, "References that
/// check an image"). Photon paths leave the point lights isotropically and go on by the BSDF
/// (`transport_mode::importance`, as the photon passes do); at every vertex with a diffuse lobe a
/// shadow ray is sent to the eye and, when it is clear, the vertex's contribution is splatted into
/// the pixel it projects to (`camera::project`). Point lights are not visible, so there is no
/// emission term. Conventions: a photon's direction is the way it travels (into the surface it
/// hits), w_e the unit direction from the vertex x to the eye E, normals the shapes' own (the BSDF
/// finds the side); pixel values are W sr^-1 m^-2 per channel, the photon-map renderer's units.
///
/// The measurement equation of the course pinhole camera. The image plane is z = 0, at distance
/// h = E.z from the eye (it looks toward -z); pixel (i, j) is the square of side p_x = WW/(W-1)
/// by p_y = WH/(H-1) about (i p_x, j p_y, 0), area A = p_x p_y. A pixel's value is the mean
/// radiance over the rays through its square, uniform in plane area (render/pixel_loop.hpp draws
/// them so):  I_ij = (1/A) \int_square L(s -> E) dA(s).
/// A plane point s seen at angle theta from the axis (cos theta = h / |s - E|) subtends
/// dA(s) = |s - E|^2 / cos theta d omega = h^2 / cos^3 theta d omega, and the direction omega meets
/// the surface point x it sees with d omega = |cos theta_x| dA(x) / |x - E|^2 (theta_x between
/// w_e and the normal at x; V = 1 when the segment x-E is clear). So
///   I_ij = \int_surfaces L_o(x -> w_e) W_ij(x) dA(x),
///   W_ij(x) = 1_ij(project(x)) V(x, E) h^2 |cos theta_x| / (A cos^3 theta |x - E|^2),
/// with cos theta = (E.z - x.z) / |x - E|. A photon path's vertices x_v, arriving in direction
/// -w_v with power beta_v (the emitted Phi times the BSDF sample weights f cos / pdf so far),
/// estimate the incident flux: E[sum_v beta_v g(x_v, w_v)] = \int dA \int L_i(x, w) |cos| g dw.
/// Taking g = f(x, w_v, w_e) W_ij(x) turns \int L_i f |cos| dw into L_o(x -> w_e), hence
///   I_ij = E[ sum_v beta_v f(x_v, w_v, w_e) W_ij(x_v) ],
/// and the image is the mean of this over N photons a light (summed over the lights). Only the
/// diffuse part of f is connected: a mirror or glass vertex has a delta f that a shadow ray to a
/// pinhole never meets. So a pixel whose rays first meet a mirror or a dielectric gets none of
/// what it sees there: the image is unbiased only where `light_trace_coverage` says so.
///
/// Determinism: photon index i of light k draws only from pcg32::keyed(stream_id{seed, k,
/// caustic, light_trace_iteration, i}). Index i of every light is one unit: its splats are summed
/// per pixel in (light, vertex) order, and units are taken in blocks of `block` consecutive
/// indices; each block's splat list is made on some thread, then the lists are added to the film
/// in block order (never as they finish, never with atomics), so the film's bits are the same for
/// any thread count. The per-unit sums of squares give each pixel's standard error (the units are
/// independent and identically distributed).
#include <photon/core/parallel.hpp>
#include <photon/core/photon.hpp>
#include <photon/math/ray.hpp>
#include <photon/random/directions.hpp>
#include <photon/random/keys.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/render/film.hpp>
#include <photon/render/render_options.hpp>
#include <photon/scene/camera.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/bsdf.hpp>
#include <photon/trace/bsdf_policy.hpp>
#include <photon/trace/jensen_events.hpp>
#include <photon/trace/path_event.hpp>
#include <photon/trace/walk.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace photon {

/// The iteration field of light-tracing streams: the last one below 2^40 (SPPM counts up from 1),
/// so a light-traced reference never reuses a photon-map pass's photons of the same seed.
inline constexpr std::uint64_t light_trace_iteration = (std::uint64_t(1) << 40) - 1;

/// Settings of light tracing (besides the shared `render_options`: size, seed, threads).
struct light_trace_options {
    std::uint64_t photons = 1'000'000; ///< photons emitted by each light
    int max_bounce = 50;               ///< a path ends after this many events
    std::size_t block = 4096;          ///< photon indices a unit of work and of merging (fixed)
};

/// The first bad light-tracing option, named as photon-render spells it, or nothing.
[[nodiscard]] inline std::optional<std::string> check(const light_trace_options& o) {
    if (o.photons < 2) return "--photons: must be at least 2 (a standard error needs two)";
    if (o.max_bounce < 0) return "--max-bounce: must be >= 0";
    if (o.block < 1) return "light_trace_options::block: must be >= 1";
    return std::nullopt;
}

/// A light-traced image and its own error estimate.
struct light_trace_result {
    film image;           ///< each pixel's estimate (W sr^-1 m^-2)
    film standard_error;  ///< each pixel's standard error, per channel (from the units' spread)
    dvec3 image_mean{0.0};      ///< the mean over all pixels
    dvec3 image_mean_error{0.0}; ///< its standard error (from each unit's whole-image sum)
    std::uint64_t photons = 0;  ///< photons a light
};

/// One splat: a pixel (row-major, top row first) and what is added to it.
struct light_splat {
    std::size_t pixel; ///< row-major index, top row first
    dvec3 value;       ///< radiance times N (the film is divided by the photon count at the end)
};

/// The light tracer's event policy: connect each diffuse vertex to the eye, then go on by the BSDF.
template <class Scene, class Bsdf = course_bsdf>
struct light_trace_events {
    const Scene* scene;      ///< the scene shadow rays are cast in
    camera view;             ///< the film's camera (its width x height)
    Bsdf bsdf{};             ///< the BSDF photons scatter by and vertices are connected with
    double importance_scale; ///< h^2 / A (see the file comment)

    /// The eye's splat of vertex e (if any) into `out`, then the BSDF's next direction or a stop.
    template <class Hit, class Rng, class Sink>
    [[nodiscard]] event_step at_event(const path_event<Hit>& e, Rng& rng, Sink& out) const {
        const dvec3 n(e.hit.normal);
        const dvec3 u = e.photon.direction();
        const dvec3 x(e.hit.point);
        if (!is_finite(x) || !is_finite(e.photon.power())) return event_step::stop(path_end::non_finite);
        if (bsdf.has_diffuse(e.material)) connect(e, x, n, -u, out);
        const double u_lobe = rng.uniform();
        const glm::dvec2 u_dir{rng.uniform(), rng.uniform()};
        const auto s = bsdf.sample(e.material, -u, n, u_lobe, u_dir, transport_mode::importance);
        if (!s) return event_step::stop(path_end::absorbed);
        return event_step::scatter(s->wi, e.photon.power() * s->weight, scatter_kind_of(s->lobe));
    }

private:
    template <class Hit, class Sink>
    void connect(const path_event<Hit>& e, const dvec3& x, const dvec3& n, const dvec3& wi, Sink& out) const {
        const dvec3 to_eye = view.viewpoint - x;
        const double d2 = glm::dot(to_eye, to_eye);
        if (!(d2 > 0.0)) return;
        const double d = std::sqrt(d2);
        const dvec3 we = to_eye / d;
        const dvec3 f = bsdf.f(e.material, we, wi, n);
        if (!(mean(f) > 0.0)) return;
        const std::optional<image_point> at = view.project(x);
        if (!at) return;
        const double column = std::floor(at->column + 0.5), row = std::floor(at->row + 0.5);
        if (!(column >= 0.0 && row >= 0.0 && column < view.width && row < view.height)) return;
        const dvec3 origin = spawn_origin(e.hit, we);
        if (const auto blocker = scene->closest_hit(ray_t(origin, we)))
            if (glm::length(dvec3(blocker->point) - origin) < glm::length(view.viewpoint - origin)) return;
        const double cos_x = std::fabs(glm::dot(we, n));
        const double cos_c = (view.viewpoint.z - x.z) / d; // > 0: project() found x in front
        const double w = importance_scale * cos_x / (cos_c * cos_c * cos_c * d2);
        const dvec3 value = e.photon.power() * f * w;
        if (!is_finite(value)) return;
        out.push_back(light_splat{std::size_t(row) * std::size_t(view.width) + std::size_t(column), value});
    }
};

/// Light-traces the film of camera `c` (its size replaced by `shared`'s width/height when set).
template <traceable_scene Scene, class Bsdf = course_bsdf>
[[nodiscard]] light_trace_result light_trace(const Scene& scene, const camera& c, const render_options& shared,
                                             const light_trace_options& options = {}, Bsdf bsdf = {}) {
    static_assert(bsdf_policy<Bsdf>, "photon::light_trace: Bsdf must satisfy photon::bsdf_policy");
    const camera view = film_camera(c, shared);
    const double pitch_x = view.world_width / (view.width - 1), pitch_y = view.world_height / (view.height - 1);
    const double h = view.viewpoint.z;
    const light_trace_events<Scene, Bsdf> policy{&scene, view, bsdf, h * h / (pitch_x * pitch_y)};
    light_trace_result out;
    out.photons = std::max<std::uint64_t>(options.photons, 1);
    out.image = film(view.width, view.height);
    film squares(view.width, view.height);
    const std::uint64_t n = out.photons;
    const std::size_t block = std::max<std::size_t>(options.block, 1);
    const std::uint64_t blocks = (n + block - 1) / block;
    const unsigned threads = shared.threads == 0 ? hardware_threads() : shared.threads;
    const std::size_t per_round = std::size_t(std::max(1u, threads)) * 4;
    struct block_out {
        std::vector<light_splat> splats; // per unit, merged per pixel, units in index order
        dvec3 sum{0.0}, sum_sq{0.0};     // the units' whole-image sums and their squares
    };
    std::vector<block_out> round(per_round);
    const auto& lights = scene.lights();
    dvec3 total(0.0), total_sq(0.0);
    const double pixels = double(out.image.size());
    for (std::uint64_t first_block = 0; first_block < blocks; first_block += per_round) {
        const std::size_t count = std::size_t(std::min<std::uint64_t>(per_round, blocks - first_block));
        parallel_for(count, threads, 1, [&](std::size_t begin, std::size_t end) {
            std::vector<light_splat> unit;
            for (std::size_t b = begin; b < end; ++b) {
                block_out& mine = round[b];
                mine.splats.clear();
                mine.sum = mine.sum_sq = dvec3(0.0);
                const std::uint64_t lo = (first_block + b) * block, hi = std::min<std::uint64_t>(n, lo + block);
                for (std::uint64_t i = lo; i < hi; ++i) {
                    unit.clear();
                    for (std::size_t k = 0; k < lights.size(); ++k) {
                        pcg32 rng = pcg32::keyed(stream_id{shared.seed, std::uint32_t(k), stream_pass::caustic,
                                                           light_trace_iteration, i});
                        photon_t p(dvec3(lights[k].location), uniform_sphere(rng), dvec3(lights[k].emissivity));
                        (void)walk(scene, p, rng, policy, unit, options.max_bounce);
                    }
                    // Sum the unit's splats per pixel (stable: in light and vertex order).
                    std::stable_sort(unit.begin(), unit.end(),
                                     [](const light_splat& a, const light_splat& b2) { return a.pixel < b2.pixel; });
                    dvec3 whole(0.0);
                    for (std::size_t s = 0; s < unit.size();) {
                        light_splat merged = unit[s];
                        for (++s; s < unit.size() && unit[s].pixel == merged.pixel; ++s) merged.value += unit[s].value;
                        whole += merged.value;
                        mine.splats.push_back(merged);
                    }
                    whole /= pixels;
                    mine.sum += whole;
                    mine.sum_sq += whole * whole;
                }
            }
        });
        for (std::size_t b = 0; b < count; ++b) { // block order: the bits never depend on threads
            for (const light_splat& s : round[b].splats) {
                out.image.pixels()[s.pixel] += s.value;
                squares.pixels()[s.pixel] += s.value * s.value;
            }
            total += round[b].sum;
            total_sq += round[b].sum_sq;
        }
        if (shared.progress) shared.progress(double(first_block + count) / double(blocks));
    }
    // Mean and standard error of the mean of N iid units: s^2 / N, s^2 = (S2 - S^2 / N) / (N - 1).
    const double nd = double(n);
    const auto error = [nd](const dvec3& s, const dvec3& s2) {
        if (nd < 2.0) return dvec3(0.0);
        return glm::sqrt(glm::max(dvec3(0.0), (s2 - s * s / nd) / (nd - 1.0)) / nd);
    };
    out.standard_error = film(view.width, view.height);
    for (std::size_t p = 0; p < out.image.size(); ++p) {
        out.standard_error.pixels()[p] = error(out.image.pixels()[p], squares.pixels()[p]);
        out.image.pixels()[p] /= nd;
    }
    out.image_mean = total / nd;
    out.image_mean_error = error(total, total_sq);
    return out;
}

/// Which pixels light tracing is unbiased for (1) and which it is not (0), row-major from the top
/// row: a pixel is covered when the rays through its centre and its four corners each meet a
/// surface with no mirror and no dielectric lobe, or nothing (rendering-notes: "every pixel whose
/// camera ray first meets a diffuse surface"; an absorbing surface or the void is 0 for both). A
/// pixel straddling a glass sphere's outline between its sample rays can be missed: five rays
/// are a test, not a proof.
template <traceable_scene Scene, class Bsdf = course_bsdf>
[[nodiscard]] std::vector<std::uint8_t> light_trace_coverage(const Scene& scene, const camera& c,
                                                             const render_options& shared) {
    const camera view = film_camera(c, shared);
    std::vector<std::uint8_t> mask(std::size_t(view.width) * std::size_t(view.height), 0);
    constexpr double corners[5][2] = {{0.5, 0.5}, {0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}};
    for (int row = 0; row < view.height; ++row)
        for (int column = 0; column < view.width; ++column) {
            bool covered = true;
            for (const auto& uv : corners) {
                const auto hit = scene.closest_hit(view.pixel_ray(column, view.height - 1 - row, uv[0], uv[1]));
                if (!hit) continue;
                const lobe_probabilities p = Bsdf::probabilities(scene.material_at(*hit));
                if (p.mirror > 0.0 || p.dielectric > 0.0) covered = false;
            }
            mask[std::size_t(row) * std::size_t(view.width) + std::size_t(column)] = covered ? 1 : 0;
        }
    return mask;
}

} // namespace photon
