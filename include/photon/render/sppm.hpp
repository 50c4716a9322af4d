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
/// ordered merge costs a log per batch (bounded: a wave of 16 batches a thread at a time).
/// Every stage runs on `threads` threads: the camera pass by rows, the photons by batches, the merge
/// by pixel ranges (each batch's log is split into 4 pixel ranges a thread as it is traced,
/// `sppm_split_log`, and the thread that takes range t adds, in batch order and log order, only
/// its pixels' splats: the
/// same sums in the same order, so the same bits), the update by pixels, the grid by item ranges (its scatter by bucket owner).
///
/// Sharded (several processes, rendering-notes "Past one machine"; sppm_wire.hpp): instead of
/// `iterate()`, every process calls `trace_camera(share)` (its contiguous rows: the pixels it
/// owns), hands every process's bytes, in rank order, to `take_camera` (the other rows' visible
/// points and radii, for its photons' grid), then `trace_photons(share)` (its contiguous batches)
/// or `trace_photons(share, claim)` (the batches `claim` hands it as it comes free, so that a
/// process slowed down by its machine takes fewer), each batch's splats written by owner as it is
/// traced, and every process's bytes to `take_photons`: it merges its own splats of each part
/// into its own pixels, in batch order (the parts name their batches), and updates them. So each owner merges its
/// pixels' splats in the order one process does, whoever traced which batch, and holds their
/// one-process state; `own_state` / `take_state` (one round, before an image) give every process
/// every pixel's. Processes that share memory may call `trace_camera(share, team)` and
/// `take_camera(team)` with a `grid_team` (hash_grid.hpp) instead: each writes its rows' visible
/// points into the team's memory, where the others read them (no camera bytes), and they build
/// the iteration's grid there once, together, each over its own pixels, instead of each the whole
/// grid. The transport (MPI, or threads in a test) is the caller's; nothing here knows it.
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
#include <photon/render/sppm_wire.hpp>
#include <photon/scene/camera.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/bsdf.hpp>
#include <photon/trace/bsdf_policy.hpp>
#include <photon/trace/flux.hpp>
#include <photon/trace/walk.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <concepts>
#include <ctime>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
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
    std::size_t batch_size = 1024;             ///< photons a batch (does not change the image)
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

/// Where an SPPM renderer's time went, summed over its iterations: wall and processor seconds
/// (std::clock: every thread of the process, so a busy machine does not inflate it) per stage.
struct sppm_profile {
    /// One stage's seconds.
    struct stage {
        double wall = 0.0; ///< elapsed (steady clock)
        double cpu = 0.0;  ///< processor time of the whole process
    };
    stage camera;  ///< visible points and direct light
    stage grid;    ///< the hash grid over the visible points
    stage photons; ///< tracing the photons into splat logs (sharded: and the logs into the photon part)
    stage merge;   ///< adding the logs into Phi and M in batch order
    stage update;  ///< the per-pixel N, r, tau update
};

/// A scene whose materials are a vector `material_at` returns references into (the sharded steps
/// send a visible point's material as its index).
template <class S>
concept scene_with_materials = requires(const S& s) {
    { s.materials() } -> std::same_as<const std::vector<material>&>;
};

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
        radii_.assign(n, 0.0);
        centres_.assign(n, dvec3(0.0));
        splat_points_.assign(n, splat_point{});
    }

    /// Runs one more iteration.
    void iterate() {
        const std::uint64_t key = std::uint64_t(done_) + 1; // iteration 0 of the keys is the one-shot passes'
        team_inputs_ = false;
        timed(profile_.camera, [&] {
            camera_rows(0, std::size_t(view_.height), key);
        });
        timed(profile_.grid, [&] { build_grid(); });
        photon_pass(key);
        timed(profile_.update, [&] { update(); });
        report(0.0);
    }

    /// Sharded step 1: the camera pass over this share's rows, which this process owns (it alone
    /// merges and updates their pixels): their visible points, Ld and beta kept here, and returned as
    /// the bytes the other processes need for their photons (sppm_wire.hpp: no beta, no Ld, the
    /// radius); the bytes are the renderer's, valid until its next `trace_camera`.
    [[nodiscard]] const std::vector<std::byte>& trace_camera(sppm_share share)
        requires scene_with_materials<Scene>
    {
        const auto [first, count] = camera_share(share, nullptr);
        const material* base = scene_->materials().data();
        wire_writer out(std::move(camera_bytes_)); // last iteration's memory
        out.reserve(16 + count * camera_wire_bytes);
        out.put(std::uint64_t(first));
        out.put(std::uint64_t(count));
        for (std::size_t p = first; p < first + count; ++p) {
            const visible_point& vp = points_[p];
            out.put(vp.mat ? std::uint32_t(vp.mat - base) : no_point);
            if (!vp.mat) continue;
            for (const dvec3& v : {vp.position, vp.normal, vp.wo}) out.put(v);
            out.put(radius_[p]);
        }
        camera_bytes_ = out.take();
        return camera_bytes_;
    }

    /// Sharded step 1 for processes that share memory (`team`, team.rank() being this process's
    /// rank): the camera pass over this share's rows, as `trace_camera(share)`, but what the other
    /// processes' photons need of its visible points (position, radius, normal, w_o, material
    /// index) is written into the team's regions 3-5 instead of into bytes: no camera round.
    /// Collective (the regions are made at the first iteration); then `take_camera(team)`.
    void trace_camera(sppm_share share, grid_team& team)
        requires scene_with_materials<Scene>
    {
        (void)camera_share(share, &team);
    }

    /// Sharded step 2: every share's camera bytes, in rank order (they must cover the rows in
    /// order; this process's own part is checked, not read: `trace_camera` kept it): sets the other
    /// pixels' visible points (without beta: only their owner uses it) and radii, builds the hash grid.
    void take_camera(sppm_parts parts)
        requires scene_with_materials<Scene>
    {
        if (!camera_traced_) throw std::logic_error("sppm: take_camera before trace_camera");
        if (team_inputs_) throw std::logic_error("sppm: take_camera(parts) after trace_camera(share, team): take_camera(team)");
        timed(profile_.camera, [&] {
            // The headers first (the parts must tile the film in order), then the parts on the threads:
            // each writes only its own pixels.
            std::vector<std::size_t> first(parts.size() + 1, 0);
            for (std::size_t r = 0; r < parts.size(); ++r) {
                wire_reader in(parts[r], "camera part " + std::to_string(r));
                const auto at = in.get<std::uint64_t>(), count = in.get<std::uint64_t>();
                if (at != first[r] || count > points_.size() - first[r]) in.fail("pixels out of order or range");
                first[r + 1] = first[r] + count;
            }
            if (first.back() != points_.size()) throw std::runtime_error("sppm: the camera parts do not cover the film");
            if (parts.size() != share_.ranks) throw std::runtime_error("sppm: a camera part a process expected");
            const auto& materials = scene_->materials();
            parallel_for(parts.size(), shared_.threads, 1, [&](std::size_t begin, std::size_t end) {
                for (std::size_t r = begin; r < end; ++r) {
                    if (r == share_.rank) continue;
                    wire_reader in(parts[r], "camera part " + std::to_string(r));
                    (void)in.get<std::uint64_t>();
                    (void)in.get<std::uint64_t>();
                    // The other processes' pixels go straight into the grid's inputs: only their
                    // owners read their visible points.
                    for (std::size_t p = first[r]; p < first[r + 1]; ++p) {
                        const auto m = in.get<std::uint32_t>();
                        if (m == no_point) {
                            grid_inputs(p, nullptr, dvec3(0.0), dvec3(0.0), dvec3(0.0), 0.0);
                            continue;
                        }
                        if (m >= materials.size()) in.fail("material " + std::to_string(m) + " out of range");
                        const std::byte* at = in.view(camera_wire_bytes - sizeof(std::uint32_t)).data(); // one check a pixel
                        double v[10];
                        std::memcpy(v, at, sizeof v);
                        if (!(v[9] > 0.0) || !std::isfinite(v[9])) in.fail("a radius not > 0");
                        radius_[p] = v[9];
                        grid_inputs(p, &materials[m], {v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}, v[9]);
                    }
                    in.finish();
                }
            });
        });
        timed(profile_.grid, [&] { build_grid(); });
        camera_taken_ = true;
    }

    /// Sharded step 2 after `trace_camera(share, team)`, collective: once every process of `team`
    /// has written its pixels' visible points, they build the iteration's hash grid together
    /// (`hash_grid::build_shared`, each over its own pixels), once, in the team's memory, which
    /// the grid and the photons' splats read until the next iteration's `trace_camera`.
    void take_camera(grid_team& team)
        requires scene_with_materials<Scene>
    {
        if (!camera_traced_ || !team_inputs_) throw std::logic_error("sppm: take_camera(team) without trace_camera(share, team)");
        if (team.rank() != share_.rank || team.ranks() != share_.ranks)
            throw std::logic_error("sppm: a grid team whose ranks are not the shares'");
        const std::size_t n = radius_.size();
        timed(profile_.grid, [&] {
            team.sync({}); // every owner's visible points written
            // The others' points name their materials in this process's scene: a process with
            // another scene (fewer materials) is refused, not read past its materials' end.
            const auto [lo, hi] = own_pixels();
            const std::size_t materials = scene_->materials().size();
            const auto check = [&](std::size_t from, std::size_t to) {
                for (std::size_t p = from; p < to; ++p)
                    if (team_radii_[p] > 0.0 && team_points_[p].material_index >= materials)
                        throw std::runtime_error("sppm: pixel " + std::to_string(p) + "'s visible point names material " +
                                                 std::to_string(team_points_[p].material_index) + " of " +
                                                 std::to_string(materials) + " (another scene on another process?)");
            };
            check(0, lo);
            check(hi, n);
            grid_.build_shared(std::span<const dvec3>(team_centres_, n), std::span<const double>(team_radii_, n), owner_bounds(),
                               team);
        });
        camera_taken_ = true;
    }

    /// The sharded steps on parts held as vectors (each a copy the caller keeps).
    void take_camera(std::span<const std::vector<std::byte>> parts)
        requires scene_with_materials<Scene>
    {
        const auto views = part_views(parts);
        take_camera(sppm_parts(views));
    }
    void take_photons(std::span<const std::vector<std::byte>> parts) {
        const auto views = part_views(parts);
        take_photons(sppm_parts(views));
    }
    void take_state(std::span<const std::vector<std::byte>> parts) {
        const auto views = part_views(parts);
        take_state(sppm_parts(views));
    }

    /// Sharded step 3: this share's contiguous photon batches traced, as bytes: batch by batch, its
    /// splats on each owning process's pixels in rank order (sppm_wire.hpp; after `take_camera` of
    /// this iteration); the bytes are the renderer's, valid until its next `trace_photons`.
    [[nodiscard]] const std::vector<std::byte>& trace_photons(sppm_share share) {
        const auto [b0, b1] = share_range(batch_count(), share);
        std::size_t next = b0;
        return trace_photons(share, [&](std::size_t batches) { return next < b1 ? next++ : batches; });
    }

    /// Sharded step 3, the batches handed out: `claim(B)` (B = the iteration's batch count) returns
    /// the next batch for this process to trace, or B when none is left; the processes' claims
    /// together must hand out every batch of [0, B) once (`take_photons` checks). It is called on
    /// this thread only (an MPI program's funneled thread), a wave of 2 batches a thread at a time
    /// (1 on one thread),
    /// and after it has returned B it is not called again this iteration: each process makes
    /// exactly one closing call an iteration (`sppm_batch_tickets` counts on it).
    template <class Claim>
    [[nodiscard]] const std::vector<std::byte>& trace_photons(sppm_share share, Claim&& claim) {
        if (!camera_taken_) throw std::logic_error("sppm: trace_photons before take_camera");
        if (share.rank != share_.rank || share.ranks != share_.ranks)
            throw std::logic_error("sppm: trace_photons with another share than trace_camera's");
        const std::uint64_t key = std::uint64_t(done_) + 1;
        const std::size_t batches = batch_count();
        if (batches > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("sppm: 2^32 photon batches or more an iteration");
        // A wave's batches are traced into the logs (kept between iterations, cleared as traced, as
        // photon_pass's are), then written into the part, so the logs hold one wave's splats.
        std::vector<std::uint32_t> wave_batches;
        std::size_t traced_batches = 0; // before this wave (for the progress report)
        std::vector<char> claimed(batches, 0);
        const std::vector<std::size_t> bounds = owner_bounds();
        if (shard_bounds_ != bounds) { // the logs are split by owner: made again for other owners
            shard_logs_.clear();
            shard_bounds_ = bounds;
        }
        // A wave: 2 batches a thread (1 on one thread, which needs no wave to keep it busy): the
        // last wave's batches are what another process may wait for at the round's end.
        const std::size_t wave = threads() == 1 ? 1 : 2 * std::size_t(threads());
        wire_writer part(std::move(photon_bytes_));
        traced_ = 0;
        timed(profile_.photons, [&] {
            for (bool more = true; more;) {
                wave_batches.clear();
                while (wave_batches.size() < wave) {
                    const std::size_t b = claim(batches);
                    if (b >= batches) {
                        more = false;
                        break;
                    }
                    if (claimed[b]) throw std::logic_error("sppm: batch " + std::to_string(b) + " claimed twice");
                    claimed[b] = 1;
                    wave_batches.push_back(std::uint32_t(b));
                }
                while (shard_logs_.size() < wave_batches.size()) shard_logs_.emplace_back(bounds); // made only when the logs grow
                trace_batches(key, traced_batches, wave_batches.size(), [&](std::size_t j) { return std::size_t(wave_batches[j]); },
                              [&](std::size_t j) -> sppm_owner_log& { return shard_logs_[j]; });
                for (std::size_t j = 0; j < wave_batches.size(); ++j) {
                    const std::size_t b = wave_batches[j];
                    encode_batch(std::uint32_t(b), shard_logs_[j], bounds.size() - 1, part);
                    traced_ += std::min(options_.photons_per_iteration, (b + 1) * options_.batch_size) - b * options_.batch_size;
                }
                traced_batches += wave_batches.size();
            }
        });
        photon_bytes_ = part.take();
        return photon_bytes_;
    }

    /// Sharded step 4: every share's photon bytes, in rank order: this process's splats of each,
    /// merged in batch order into its own pixels' Phi and M, then the per-pixel update (the
    /// other pixels' M stays 0: they are their owners'); the iteration is done.
    void take_photons(sppm_parts parts) {
        if (!camera_taken_) throw std::logic_error("sppm: take_photons before take_camera");
        const std::vector<std::size_t> bounds = owner_bounds();
        const std::size_t batches = batch_count();
        std::vector<sppm_decoded_part>& decoded = decoded_; // last iteration's memory
        decoded.resize(parts.size());
        timed(profile_.merge, [&] {
            parallel_for(parts.size(), shared_.threads, 1, [&](std::size_t begin, std::size_t end) {
                for (std::size_t r = begin; r < end; ++r)
                    decode_splats(parts[r], bounds, share_.rank, batches, "photon part " + std::to_string(r), decoded[r]);
            });
            // Every batch in exactly one part; merged in batch order, as one process merges them.
            std::vector<std::span<const std::byte>> logs(batches);
            std::vector<std::size_t> holder(batches, 0); // 1 + the part that holds the batch; 0: none yet
            for (std::size_t r = 0; r < decoded.size(); ++r)
                for (const sppm_batch_splats& b : decoded[r].batches) {
                    if (const std::size_t h = holder[b.batch]; h != 0)
                        throw std::runtime_error(h == r + 1 ? "sppm: photon part " + std::to_string(r) + " holds batch " + std::to_string(b.batch) + " twice"
                                                            : "sppm: photon parts " + std::to_string(h - 1) + " and " + std::to_string(r) + " both hold batch " + std::to_string(b.batch));
                    holder[b.batch] = r + 1;
                    logs[b.batch] = b.splats;
                }
            if (const auto missing = std::find(holder.begin(), holder.end(), std::size_t(0)); missing != holder.end())
                throw std::runtime_error("sppm: the photon parts do not hold batch " + std::to_string(missing - holder.begin()));
            merge(logs);
        });
        timed(profile_.update, [&] { update(); });
        camera_taken_ = camera_traced_ = false;
        report(0.0);
    }

    /// Sharded, after any iteration: this process's own pixels' state (Ld, tau, radius, N), as bytes.
    [[nodiscard]] std::vector<std::byte> own_state() const {
        const auto [lo, hi] = own_pixels();
        wire_writer out;
        out.reserve(16 + (hi - lo) * state_wire_bytes);
        out.put(std::uint64_t(lo));
        out.put(std::uint64_t(hi - lo));
        for (std::size_t p = lo; p < hi; ++p) {
            out.put(ld_[p]);
            out.put(tau_[p]);
            out.put(radius_[p]);
            out.put(n_[p]);
        }
        return out.take();
    }

    /// Sharded: every process's `own_state`, in rank order: afterwards this process holds every
    /// pixel's state, the one-process state (for `image`, `radii`, `counts`).
    void take_state(sppm_parts parts) {
        std::size_t at = 0;
        for (std::size_t r = 0; r < parts.size(); ++r) {
            wire_reader in(parts[r], "state part " + std::to_string(r));
            const auto first = in.get<std::uint64_t>(), count = in.get<std::uint64_t>();
            if (first != at || count > radius_.size() - at) in.fail("pixels out of order or range");
            for (std::size_t p = at; p < at + count; ++p) {
                ld_[p] = in.get_vec();
                tau_[p] = in.get_vec();
                radius_[p] = in.get<double>();
                n_[p] = in.get<double>();
            }
            in.finish();
            at += count;
        }
        if (at != radius_.size()) throw std::runtime_error("sppm: the state parts do not cover the film");
    }

    /// Iterations run so far.
    [[nodiscard]] int iterations_done() const noexcept { return done_; }
    /// Sharded: the photons this process traced in its last `trace_photons`.
    [[nodiscard]] std::size_t photons_traced() const noexcept { return traced_; }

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
    /// Where the time went so far.
    [[nodiscard]] const sppm_profile& profile() const noexcept { return profile_; }

private:
    /// The sharded camera pass over `share`'s rows, their grid inputs written into `team`'s
    /// regions when given, else into this process's arrays; returns their first pixel and pixel
    /// count.
    std::pair<std::size_t, std::size_t> camera_share(sppm_share share, grid_team* team) {
        if (camera_traced_) throw std::logic_error("sppm: trace_camera twice in an iteration (its rows' Ld would be added twice)");
        if (team && (team->rank() != share.rank || team->ranks() != share.ranks))
            throw std::logic_error("sppm: a grid team whose ranks are not the shares'");
        team_inputs_ = team != nullptr;
        if (team) {
            const std::size_t n = radius_.size();
            team_centres_ = team_array<dvec3>(*team, 3, n);
            team_radii_ = team_array<double>(*team, 4, n);
            team_points_ = team_array<splat_point>(*team, 5, n);
        }
        const auto [row0, row1] = share_range(std::size_t(view_.height), share);
        const std::size_t w = std::size_t(view_.width);
        timed(profile_.camera, [&] {
            camera_rows(row0, row1, std::uint64_t(done_) + 1);
        });
        share_ = share;
        camera_traced_ = true;
        camera_taken_ = false;
        return {row0 * w, (row1 - row0) * w};
    }

    /// `n` T's in region k of `team`, on a cache line (the team's regions are aligned to 64 bytes).
    template <class T>
    static T* team_array(grid_team& team, std::size_t k, std::size_t n) {
        std::byte* const at = team.region(k, std::max<std::size_t>(n, 1) * sizeof(T));
        if (reinterpret_cast<std::uintptr_t>(at) % 64 != 0) throw std::logic_error("sppm: a grid team's region not aligned to 64 bytes");
        return reinterpret_cast<T*>(at);
    }

    template <class F>
    static void timed(sppm_profile::stage& s, F&& f) {
        const auto w0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        f();
        s.cpu += double(std::clock() - c0) / CLOCKS_PER_SEC;
        s.wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    }

    [[nodiscard]] unsigned threads() const noexcept {
        return std::max(1u, shared_.threads == 0 ? hardware_threads() : shared_.threads);
    }

    /// Pixel p is owned by process r when owner_bounds()[r] <= p < owner_bounds()[r + 1]: its rows.
    [[nodiscard]] std::vector<std::size_t> owner_bounds() const {
        std::vector<std::size_t> b(std::size_t(share_.ranks) + 1);
        for (unsigned r = 0; r <= share_.ranks; ++r)
            b[r] = share_range(std::size_t(view_.height), sppm_share{r, share_.ranks}).first * std::size_t(view_.width);
        b.back() = radius_.size();
        return b;
    }

    /// This process's own pixels [lo, hi) (its rows; all of them before any sharded step).
    [[nodiscard]] std::pair<std::size_t, std::size_t> own_pixels() const {
        const auto b = owner_bounds();
        return {b[share_.rank], b[share_.rank + 1]};
    }

    [[nodiscard]] std::size_t batch_count() const noexcept {
        return (options_.photons_per_iteration + options_.batch_size - 1) / options_.batch_size;
    }

    /// Tells `progress` the run's fraction done (of `options.iterations`): the iterations done and
    /// `within` of the one under way.
    void report(double within) const {
        if (!shared_.progress) return;
        shared_.progress(std::min(1.0, (double(done_) + within) / double(std::max(1, options_.iterations))));
    }

    /// The camera pass over rows [row0, row1): each pixel's visible point, and its direct light
    /// added to Ld.
    void camera_rows(std::size_t row0, std::size_t row1, std::uint64_t key) {
        parallel_for(row1 - row0, shared_.threads, 1, [&](std::size_t begin, std::size_t end) {
            for (std::size_t row = row0 + begin; row < row0 + end; ++row)
                for (int column = 0; column < view_.width; ++column) {
                    const std::size_t p = std::size_t(row) * std::size_t(view_.width) + std::size_t(column);
                    pcg32 rng = pcg32::keyed(camera_stream(shared_.seed, p, key));
                    const double u = rng.uniform();
                    const double v = rng.uniform();
                    const int j = view_.height - 1 - int(row);
                    const visible_point vp = visible(view_.pixel_ray(column, j, u, v), rng);
                    points_[p] = vp;
                    grid_inputs(p, vp.mat, vp.position, vp.normal, vp.wo, radius_[p]);
                    if (vp.mat) ld_[p] += vp.beta * direct(vp);
                }
        });
    }

    /// Pixel p's entries in the grid's inputs (its visible point's position and radius, what its
    /// splats read), written as its visible point is found or arrives: a separate pass over the
    /// film copying them out of the visible points took 17 ns a pixel, 0.6 % of an SPPM run.
    void grid_inputs(std::size_t p, const material* mat, const dvec3& position, const dvec3& normal, const dvec3& wo,
                     double radius) noexcept {
        std::uint32_t index = splat_point::none; // read only where other processes read the point
        if constexpr (scene_with_materials<Scene>)
            if (mat && team_inputs_) index = std::uint32_t(mat - scene_->materials().data());
        (team_inputs_ ? team_radii_ : radii_.data())[p] = mat ? radius : 0.0;
        (team_inputs_ ? team_centres_ : centres_.data())[p] = mat ? position : dvec3(0.0);
        (team_inputs_ ? team_points_ : splat_points_.data())[p] = {normal, wo, mat, index};
    }

    /// The hash grid over this iteration's visible points, each with its pixel's radius (rebuilt
    /// into the last iteration's memory; its inputs are set pixel by pixel, `grid_inputs`).
    void build_grid() { grid_.build(centres_, radii_, shared_.threads); }

    /// The per-pixel update (pbrt-v4, SPPMIntegrator: N, r, tau with gamma = alpha); then a new iteration.
    void update() {
        parallel_for(radius_.size(), shared_.threads, 1 << 14, [&](std::size_t begin, std::size_t end) {
            for (std::size_t p = begin; p < end; ++p) {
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
        });
        ++done_;
    }

    /// The fixed-order merge of whole logs as the sharded parts hold them (wire splats, their
    /// pixels checked by `decode_splats`): the logs in order, each in photon order, into Phi and M.
    /// Thread t of T takes the pixels [n t / T, n (t + 1) / T) and skips the others' splats.
    void merge(std::span<const std::span<const std::byte>> logs) {
        std::size_t splats = 0;
        for (const auto& log : logs) splats += log.size() / splat_wire_bytes;
        const unsigned t_count = splats < 8192 ? 1u : threads(); // a small merge is not worth the threads
        parallel_for(t_count, t_count, 1, [&](std::size_t t0, std::size_t t1) {
            const auto [lo, hi] = share_range(phi_.size(), sppm_share{unsigned(t0), t_count});
            (void)t1;
            for (const auto& log : logs)
                for (std::size_t at = 0; at < log.size(); at += splat_wire_bytes) {
                    const std::uint32_t pixel = wire_splat::pixel_at(log.data() + at);
                    if (pixel >= lo && pixel < hi) {
                        phi_[pixel] += wire_splat::value_at(log.data() + at);
                        ++m_[pixel];
                    }
                }
        });
    }

    /// The split logs of a wave, in batch order, into Phi and M: a thread adds part t of each, for
    /// the parts t it takes (their pixels are disjoint: no thread touches another's).
    void merge(std::span<const sppm_split_log> logs) {
        const std::size_t parts = logs.empty() ? 1 : logs.front().parts();
        parallel_for(parts, threads(), 1, [&](std::size_t t, std::size_t) {
            for (const sppm_split_log& log : logs)
                for (const sppm_splat& s : log.part(t)) {
                    phi_[s.pixel] += s.value;
                    ++m_[s.pixel];
                }
        });
    }

    /// Traces n batches, the j-th being batch `batch(j)` of the iteration, into `log_of(j)` (a
    /// vector or a split log, cleared first), on the threads; `before`: batches this process traced
    /// earlier in the iteration (for the progress report).
    template <class Batch, class LogOf>
    void trace_batches(std::uint64_t key, std::size_t before, std::size_t n, Batch&& batch, LogOf&& log_of) {
        const auto& lights = scene_->lights();
        const std::size_t total = options_.photons_per_iteration;
        const std::vector<std::size_t> shares = lights.empty() ? std::vector<std::size_t>{} : physical_flux{}.shares(lights, total);
        std::vector<std::size_t> first(lights.size() + 1, 0); // photon g is light k's g - first[k]
        for (std::size_t k = 0; k < lights.size(); ++k) first[k + 1] = first[k] + shares[k];
        // Points another process wrote (the team's) name their material by index.
        const material* by_index = nullptr;
        if constexpr (scene_with_materials<Scene>)
            if (team_inputs_) by_index = scene_->materials().data();
        const sppm_events<Bsdf> policy{bsdf_, &grid_, team_inputs_ ? team_points_ : splat_points_.data(), by_index};
        const std::size_t size = options_.batch_size, batches = batch_count();
        std::atomic<std::size_t> traced{0};
        std::mutex progress_mutex;
        parallel_for(n, shared_.threads, 1, [&](std::size_t begin, std::size_t end) {
            for (std::size_t j = begin; j < end; ++j) {
                auto& log = log_of(j);
                log.clear();
                if (lights.empty()) continue; // no photons: empty logs
                const std::size_t g0 = batch(j) * size, g1 = std::min(total, g0 + size);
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
                const std::size_t done = traced.fetch_add(1) + 1;
                if (shared_.progress) {
                    const std::lock_guard lock(progress_mutex);
                    report(double(before + done) / double(batches + 1));
                }
            }
        });
    }

    /// All of this iteration's photons, in waves of 16 batches a thread: traced, then merged.
    void photon_pass(std::uint64_t key) {
        const std::size_t batches = batch_count();
        const std::size_t wave = std::size_t(threads()) * 16;
        // Split into pixel ranges as they are traced: 4 a thread, handed out to the threads as they
        // come free, since the splats crowd into the lit pixels (mirror-caustic 320 x 240: 55 % of
        // them in the lower half of the film, so 2 halves cap the merge at 1.8x). One range on
        // one thread, or for a wave small enough.
        const unsigned parts = options_.photons_per_iteration < 8192 || threads() == 1 ? 1u : 4 * threads();
        // The logs are kept from one iteration to the next (cleared, not freed): made afresh, their
        // growth cost ~1,200 page faults an iteration on 2 threads (mirror-caustic 320 x 240,
        // 100,000 photons), and faults taken by two threads of one process at once contend.
        // The film, the threads and the batches are the renderer's own, fixed at construction, so
        // the logs are made at the first iteration only.
        if (wave_logs_.empty()) wave_logs_.assign(std::min(wave, batches), sppm_split_log(phi_.size(), parts));
        for (std::size_t b0 = 0; b0 < batches; b0 += wave) {
            const std::span<sppm_split_log> these(wave_logs_.data(), std::min(batches, b0 + wave) - b0);
            timed(profile_.photons, [&] {
                trace_batches(key, b0, these.size(), [&](std::size_t j) { return b0 + j; },
                              [&](std::size_t j) -> sppm_split_log& { return these[j]; });
            });
            timed(profile_.merge, [&] { merge(these); });
        }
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

    const Scene* scene_;
    camera view_;
    sppm_options options_;
    render_options shared_;
    Bsdf bsdf_;
    int done_ = 0;
    std::size_t traced_ = 0;     // sharded: photons of the last trace_photons
    bool camera_traced_ = false; // sharded: trace_camera ran this iteration
    bool camera_taken_ = false;  // sharded: take_camera ran this iteration
    sppm_share share_{};         // sharded: this process's place (its rows are the pixels it owns)
    std::vector<double> radius_, n_;
    std::vector<dvec3> tau_, ld_, phi_;
    std::vector<std::uint64_t> m_;
    std::vector<visible_point> points_;
    std::vector<double> radii_;  // this iteration's: radius_ where a visible point is, else 0
    std::vector<dvec3> centres_; // this iteration's visible points' positions (0 where none)
    std::vector<splat_point> splat_points_; // what the photons' splats read of the visible points
    // Or, after trace_camera(share, team), the team's regions 3-5 hold the grid's inputs and the
    // splat points, each owner's pixels written by it (valid until the team's regions grow).
    bool team_inputs_ = false;
    dvec3* team_centres_ = nullptr;
    double* team_radii_ = nullptr;
    splat_point* team_points_ = nullptr;
    hash_grid grid_;
    std::vector<sppm_split_log> wave_logs_; // photon_pass's logs, their memory kept between iterations
    std::vector<sppm_owner_log> shard_logs_;  // trace_photons' logs, one a batch of a wave, kept the same way
    std::vector<std::size_t> shard_bounds_; // the owners' pixels the logs are split by
    // The sharded steps' bytes, kept between iterations as the logs are (fresh megabyte buffers
    // cost their page faults every iteration): this process's camera and photon parts, and its
    // splats of every photon part, batch by batch (views into that round's parts, read only within
    // take_photons).
    std::vector<std::byte> camera_bytes_, photon_bytes_;
    std::vector<sppm_decoded_part> decoded_;
    sppm_profile profile_;
};

} // namespace photon
