#pragma once
/// \file
/// `sppm_renderer<Scene, Bsdf>`: stochastic progressive photon mapping (Hachisuka and Jensen 2009,
/// as pbrt-v4's SPPMIntegrator writes it; rendering-notes, "Progressive photon mapping"). Each
/// iteration i (0, 1, ...):
/// 1. camera pass: pixel p draws from `pcg32::keyed(camera_stream(seed, p, i + 1))` a jitter in its
///    square and follows the camera ray through mirror and dielectric events (the BSDF in radiance
///    mode, up to `max_depth` events) to its first vertex with a diffuse lobe: the visible point,
///    with the path's throughput beta. At a surface with diffuse and specular lobes the path stops
///    there with probability q = P_d / (P_d + P_s + P_t) (beta / q) or goes on specularly (beta x
///    the sample's weight x (P_s + P_t) / (1 - q)): unbiased, and q = 1 on a purely diffuse
///    surface, so a Lambert wall never kills a camera path. The direct light at the visible point
///    (a shadow ray to each point light, f I |cos| / d^2, I = Phi / 4 pi) times beta is added to Ld;
/// 2. a hash grid (hash_grid.hpp) over the visible points, each with its pixel's radius r;
/// 3. photon pass: P photons, light k taking n_k of them in proportion to its power
///    (`physical_flux::shares`), each with power Phi_k P / n_k; photon j of light k draws only from
///    `pcg32::keyed(stream_id{seed, k, global, i + 1, j})` and walks the scene by the one walk with
///    `sppm_events` (sppm_events.hpp): at bounce >= 1, on a diffuse surface, it adds f Phi_photon to
///    Phi and 1 to M of every visible point within its radius;
/// 4. per pixel with M > 0, gamma = `alpha` (2/3): N' = N + gamma M, r' = r sqrt(N' / (N + M)),
///    tau' = (tau + beta Phi) r'^2 / r^2.
/// The pixel's value after I iterations: Ld / I + tau / (I P pi r^2).
///
/// Determinism (the same bits for any thread count and any batch size): every stream is keyed by
/// its id, never by the thread; camera-side sums are per pixel; and the photon pass is split into
/// batches of `batch_size` consecutive photons (in light, then index order), each tracing into its
/// own splat log, and the logs are merged into Phi and M in batch order, splat by splat. So every
/// pixel's Phi is the floating-point sum of its splats in photon order, whatever the batches and
/// whoever traced them: a fixed-order merge. It was chosen over exact fixed-point accumulation
/// because the splats' magnitudes span many decades (beta f Phi near a caustic against a dim wall):
/// a fixed point would need a scale per scene and could overflow or lose the small ones; the
/// ordered merge costs a log per batch (bounded: a wave of 4 batches a thread at a time).
#include <photon/core/parallel.hpp>
#include <photon/core/photon.hpp>
#include <photon/math/ray.hpp>
#include <photon/random/directions.hpp>
#include <photon/random/keys.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/render/film.hpp>
#include <photon/render/hash_grid.hpp>
#include <photon/render/render_options.hpp>
#include <photon/render/sppm_events.hpp>
#include <photon/scene/camera.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/bsdf.hpp>
#include <photon/trace/bsdf_policy.hpp>
#include <photon/trace/flux.hpp>
#include <photon/trace/walk.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace photon {

/// Settings of SPPM (besides the shared `render_options`; its samples_per_pixel is not used: one
/// camera path a pixel per iteration).
struct sppm_options {
    int iterations = 16;                       ///< iterations (camera pass + photon pass each)
    std::size_t photons_per_iteration = 100'000; ///< P: photons emitted per iteration
    double initial_radius = 0.1;               ///< r_0 of every pixel (scene units)
    double alpha = 2.0 / 3.0;                  ///< gamma: the fraction of new photons kept
    std::size_t batch_size = 4096;             ///< photons a batch (does not change the image)
    int max_depth = 8;                         ///< specular events a camera path follows
    int max_bounce = 50;                       ///< photon paths end after this many events
};

/// The first bad SPPM option, named as photon-render spells it, or nothing.
[[nodiscard]] inline std::optional<std::string> check(const sppm_options& o) {
    if (o.iterations < 1) return "--iterations: must be at least 1";
    if (o.photons_per_iteration < 1) return "--photons-per-iteration: must be at least 1";
    if (!(o.initial_radius > 0.0) || !std::isfinite(o.initial_radius)) return "--radius: must be > 0";
    if (!(o.alpha > 0.0 && o.alpha <= 1.0)) return "--alpha: must be in (0, 1]";
    if (o.batch_size < 1) return "--batch: must be at least 1";
    if (o.max_depth < 0) return "--depth: must be >= 0";
    if (o.max_bounce < 0) return "--max-bounce: must be >= 0";
    return std::nullopt;
}

/// SPPM over a scene, one iteration at a time (see the file comment).
template <traceable_scene Scene, class Bsdf = course_bsdf>
class sppm_renderer {
    static_assert(bsdf_policy<Bsdf>, "photon::sppm_renderer: Bsdf must satisfy photon::bsdf_policy");

public:
    /// A renderer of `scene` (it must outlive the renderer) through camera `c` (its size replaced
    /// by `shared`'s width/height when set).
    sppm_renderer(const Scene& scene, const camera& c, sppm_options options, render_options shared, Bsdf bsdf = {})
        : scene_(&scene), view_(film_camera(c, shared)), options_(options), shared_(std::move(shared)),
          bsdf_(std::move(bsdf)) {
        const std::size_t n = std::size_t(view_.width) * std::size_t(view_.height);
        radius_.assign(n, options_.initial_radius);
        n_.assign(n, 0.0);
        tau_.assign(n, dvec3(0.0));
        ld_.assign(n, dvec3(0.0));
        phi_.assign(n, dvec3(0.0));
        m_.assign(n, 0);
        points_.assign(n, visible_point{});
    }

    /// Runs one more iteration.
    void iterate() {
        const std::uint64_t key = std::uint64_t(done_) + 1; // iteration 0 of the keys is the one-shot passes'
        camera_pass(key);
        std::vector<double> radii(radius_.size(), 0.0);
        std::vector<dvec3> centres(radius_.size(), dvec3(0.0));
        for (std::size_t p = 0; p < radius_.size(); ++p) {
            if (!points_[p].mat) continue;
            radii[p] = radius_[p];
            centres[p] = points_[p].position;
        }
        const hash_grid grid(centres, radii);
        photon_pass(key, grid, radii);
        // The per-pixel update (pbrt-v4, SPPMIntegrator: N, r, tau with gamma = alpha).
        for (std::size_t p = 0; p < radius_.size(); ++p) {
            if (m_[p] > 0) {
                const double m = double(m_[p]);
                const double n_new = n_[p] + options_.alpha * m;
                const double r_new = radius_[p] * std::sqrt(n_new / (n_[p] + m));
                tau_[p] = (tau_[p] + points_[p].beta * phi_[p]) * (r_new * r_new) / (radius_[p] * radius_[p]);
                n_[p] = n_new;
                radius_[p] = r_new;
            }
            phi_[p] = dvec3(0.0);
            m_[p] = 0;
        }
        ++done_;
    }

    /// Iterations run so far.
    [[nodiscard]] int iterations_done() const noexcept { return done_; }

    /// The image after the iterations so far: Ld / I + tau / (I P pi r^2) (black before any).
    [[nodiscard]] film image() const {
        film out(view_.width, view_.height);
        if (done_ == 0) return out;
        const double iters = double(done_);
        const double photons = double(options_.photons_per_iteration);
        for (std::size_t p = 0; p < radius_.size(); ++p)
            out.pixels()[p] =
                ld_[p] / iters + tau_[p] / (iters * photons * std::numbers::pi * radius_[p] * radius_[p]);
        return out;
    }

    /// Each pixel's current radius (row-major, top row first).
    [[nodiscard]] const std::vector<double>& radii() const noexcept { return radius_; }
    /// Each pixel's kept photon count N (row-major, top row first).
    [[nodiscard]] const std::vector<double>& counts() const noexcept { return n_; }
    /// The camera the film is rendered through.
    [[nodiscard]] const camera& view() const noexcept { return view_; }
    /// The settings.
    [[nodiscard]] const sppm_options& options() const noexcept { return options_; }

private:
    void camera_pass(std::uint64_t key) {
        parallel_for(std::size_t(view_.height), shared_.threads, 1, [&](std::size_t begin, std::size_t end) {
            for (std::size_t row = begin; row < end; ++row)
                for (int column = 0; column < view_.width; ++column) {
                    const std::size_t p = std::size_t(row) * std::size_t(view_.width) + std::size_t(column);
                    pcg32 rng = pcg32::keyed(camera_stream(shared_.seed, p, key));
                    const double u = rng.uniform();
                    const double v = rng.uniform();
                    const int j = view_.height - 1 - int(row);
                    points_[p] = visible(view_.pixel_ray(column, j, u, v), rng);
                    if (points_[p].mat) ld_[p] += points_[p].beta * direct(points_[p]);
                }
        });
    }

    /// The camera path's first diffuse vertex (see the file comment, step 1).
    visible_point visible(ray_t r, pcg32& rng) const {
        dvec3 beta(1.0);
        for (int depth = 0;; ++depth) {
            const auto h = scene_->closest_hit(r);
            if (!h) return {};
            const material& m = scene_->material_at(*h);
            const dvec3 n(h->normal), wo = -dvec3(r.direction());
            const lobe_probabilities pr = Bsdf::probabilities(m);
            const double spec = pr.mirror + pr.dielectric;
            const double q = pr.diffuse > 0.0 ? pr.diffuse / (pr.diffuse + spec) : 0.0;
            const bool last = depth >= options_.max_depth || !(spec > 0.0);
            if (q > 0.0 && (q >= 1.0 || last || rng.uniform() < q)) {
                const double keep = last ? 1.0 : q; // a last vertex is taken whatever: not a choice
                return {dvec3(h->point), n, wo, beta / keep, double(h->error_scale), &m};
            }
            if (last) return {};
            // Only the specular lobes: u_lobe uniform in [P_d, P_d + P_s + P_t).
            const double u = pr.diffuse + rng.uniform() * spec;
            const glm::dvec2 u_dir(rng.uniform(), rng.uniform());
            const std::optional<bsdf_sample> s =
                bsdf_.sample(m, wo, n, std::min(u, std::nextafter(pr.diffuse + spec, 0.0)), u_dir, transport_mode::radiance);
            if (!s || !s->specular()) return {};
            // weight = colour / P_lobe; the lobe was picked with (1 - q) P_lobe / spec.
            beta *= s->weight * spec / (1.0 - q);
            if (!(mean(beta) > 0.0) || !is_finite(beta)) return {};
            r = ray_t(spawn_origin(*h, s->wi), s->wi);
        }
    }

    /// Shadow rays from a visible point: sum over lights of f I |cos| / d^2 where the light is visible.
    dvec3 direct(const visible_point& vp) const {
        dvec3 sum(0.0);
        for (const light& l : scene_->lights()) {
            const dvec3 to = dvec3(l.location) - vp.position;
            const double d2 = glm::dot(to, to);
            if (!(d2 > 0.0)) continue;
            const dvec3 wi = to / std::sqrt(d2);
            const dvec3 f = bsdf_.f(*vp.mat, vp.wo, wi, vp.normal);
            if (!(mean(f) > 0.0)) continue;
            const dvec3 origin = spawn_origin_at(vp, wi);
            const auto blocker = scene_->closest_hit(ray_t(origin, wi));
            if (blocker && glm::length(dvec3(blocker->point) - origin) < glm::length(dvec3(l.location) - origin))
                continue;
            sum += f * (dvec3(l.emissivity) / (4.0 * std::numbers::pi)) * std::fabs(glm::dot(wi, vp.normal)) / d2;
        }
        return sum;
    }

    /// A shadow ray's origin off a visible point (the tracer's margin rule, math/optics.hpp).
    static dvec3 spawn_origin_at(const visible_point& vp, const dvec3& wi) noexcept {
        return spawn_origin(vp.position, vp.normal, wi, vp.error_scale);
    }

    void photon_pass(std::uint64_t key, const hash_grid& grid, const std::vector<double>& radii) {
        const auto& lights = scene_->lights();
        if (lights.empty()) return;
        const std::size_t total = options_.photons_per_iteration;
        const std::vector<std::size_t> shares = physical_flux{}.shares(lights, total);
        std::vector<std::size_t> first(lights.size() + 1, 0); // photon g is light k's g - first[k]
        for (std::size_t k = 0; k < lights.size(); ++k) first[k + 1] = first[k] + shares[k];
        const sppm_events<Bsdf> policy{bsdf_, &grid, &points_, &radii};
        const std::size_t batch = options_.batch_size;
        const std::size_t batches = (total + batch - 1) / batch;
        const unsigned threads = shared_.threads == 0 ? hardware_threads() : shared_.threads;
        const std::size_t wave = std::size_t(std::max(1u, threads)) * 4;
        std::vector<std::vector<sppm_splat>> logs(wave);
        for (std::size_t b0 = 0; b0 < batches; b0 += wave) {
            const std::size_t b1 = std::min(batches, b0 + wave);
            parallel_for(b1 - b0, threads, 1, [&](std::size_t begin, std::size_t end) {
                for (std::size_t b = begin; b < end; ++b) {
                    std::vector<sppm_splat>& log = logs[b];
                    log.clear();
                    const std::size_t g0 = (b0 + b) * batch, g1 = std::min(total, g0 + batch);
                    std::size_t k = 0;
                    for (std::size_t g = g0; g < g1; ++g) {
                        while (g >= first[k + 1]) ++k;
                        const light& source = lights[k];
                        const std::uint64_t index = g - first[k];
                        pcg32 rng = pcg32::keyed(stream_id{shared_.seed, std::uint32_t(k), stream_pass::global, key, index});
                        const dvec3 power = physical_flux{}.emitted_power(source) * (double(total) / double(shares[k]));
                        photon_t ph(source.location, physical_directions{}.emit(rng), power);
                        (void)walk(*scene_, ph, rng, policy, log, options_.max_bounce);
                    }
                }
            });
            // The fixed-order merge: batches in order, each log in photon order.
            for (std::size_t b = 0; b < b1 - b0; ++b)
                for (const sppm_splat& s : logs[b]) {
                    phi_[s.pixel] += s.value;
                    ++m_[s.pixel];
                }
        }
    }

    const Scene* scene_;
    camera view_;
    sppm_options options_;
    render_options shared_;
    Bsdf bsdf_;
    int done_ = 0;
    std::vector<double> radius_, n_;
    std::vector<dvec3> tau_, ld_, phi_;
    std::vector<std::uint64_t> m_;
    std::vector<visible_point> points_;
};

} // namespace photon
