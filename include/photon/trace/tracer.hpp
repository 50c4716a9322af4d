#pragma once
/// \file
/// `photon_tracer<Scene, Bundle>`: the assignment's photon pass. `shoot()` emits caustic and
/// global photons from every light until the requested number of each kind has stuck;
/// `caustic()` and `global()` trace one photon, as spec-notes specifies:
/// - caustic: light -> transmissive+ -> opaque surface. A photon refracts through every
///   transmissive object it meets (mirrored on total internal reflection) and sticks on the first
///   opaque surface after at least one bounce; an opaque first hit discards it;
/// - global: at each hit, Russian roulette on r = genrand(0, 1): r < Kd diffuse bounce,
///   Kd <= r < Kd + Ks mirror bounce, otherwise it sticks. Global photons never transmit.
/// Both discard a photon that escapes the scene or passes `max_bounce` bounces. No stored photon
/// has a NaN or infinite coordinate, and no scene can make `shoot()` loop forever.
///
/// Random streams and threads (`tracer_options::streams`, `threads`):
/// - sequential: one generator, seeded once with `seed`, drawn in emission order, caustic pass
///   first: the assignment's single `srand(seed)` sequence. Inherently serial: it runs on one
///   thread whatever `threads` says.
/// - keyed: photon i of light k draws only from `Rng::keyed(seed, k, i)` (the global pass sets
///   the top bit of i), so its path does not depend on the thread that traces it. Photons are traced
///   in batches of consecutive indices on `threads` threads, the outcomes are kept in index order,
///   and a light's share is the first N stored photons by index; the ones traced past the N-th are
///   dropped. The stored photons, their order, their bits and every count in `pass_stats` are the
///   same for any thread count (1 included) and any batch size.
/// - automatic (the default): sequential when the RNG is a single-sequence one (`spec_rand`) and
///   the run has one thread; keyed otherwise. So the spec bundle reproduces `srand(seed)` on one
///   thread and, on several, gives a keyed sample (glibc's generator, states from the key; see
///   glibc_rand.hpp) that is identical for every thread count >= 2 but not equal to the 1-thread
///   one. Ask for `keyed` explicitly to get that same keyed sample on one thread. The physical
///   bundle (pcg32) is keyed in every case. `pass_stats::streams` says which mode ran.
/// The give-up bounds count emitted photons by index in both modes, so they hold as before.
#include <photon/core/parallel.hpp>
#include <photon/core/photon.hpp>
#include <photon/math/optics.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/material.hpp>
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/bundles.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace photon {

/// The two kinds of photon.
enum class photon_kind { caustic, global };

/// How one photon's path ended.
enum class path_end : std::uint8_t {
    stored,           ///< it stuck (the assignment's `true`)
    escaped,          ///< it hit nothing
    bounce_limit,     ///< it bounced more than max_bounce times
    opaque_first_hit, ///< caustic only: its first hit was opaque
    non_finite,       ///< its hit point was not finite (never stored; never seen in practice)
};

/// Where a photon's random numbers come from (see the file comment).
enum class stream_mode : std::uint8_t {
    automatic,  ///< sequential for a single-sequence RNG on one thread, keyed otherwise
    sequential, ///< one generator seeded once, photons in emission order, one thread
    keyed,      ///< one stream per (seed, light, photon index), any number of threads
};

/// "sequential", "keyed" or "automatic".
[[nodiscard]] inline const char* to_string(stream_mode m) noexcept {
    switch (m) {
    case stream_mode::sequential: return "sequential";
    case stream_mode::keyed: return "keyed";
    case stream_mode::automatic: break;
    }
    return "automatic";
}

/// How far a pass has got; given to `tracer_options::progress`.
struct progress_report {
    photon_kind kind = photon_kind::caustic;
    std::size_t stored = 0;    ///< photons of this pass stored so far
    std::size_t requested = 0; ///< photons this pass stores when done
    std::uint64_t emitted = 0; ///< photons of this pass emitted so far
};

/// Tracer settings.
struct tracer_options {
    std::uint64_t seed = 1; ///< spec: the `srand` seed (glibc's default is 1)
    int max_bounce = 5;     ///< a path with bounce > max_bounce is discarded
    /// Give up a light's share when this many photons were emitted and none stuck.
    std::uint64_t give_up_after = 1'000'000;
    /// Give up a light's share when it emitted this many times its share.
    std::uint64_t max_emitted_per_photon = 10'000;
    /// Threads to trace on (keyed streams only); 0: every hardware thread.
    unsigned threads = 1;
    /// Which random streams to use; see the file comment.
    stream_mode streams = stream_mode::automatic;
    /// Photons traced per batch in a keyed run; 0: chosen from the pass's storage rate. It changes
    /// only speed and memory, never the photons.
    std::size_t batch = 0;
    /// Called on the calling thread every few thousand photons (may be empty).
    std::function<void(const progress_report&)> progress{};
};

/// How many photons of each kind to store.
struct shoot_request {
    std::size_t caustic = 250'000;
    std::size_t global = 250'000;
};

/// Counts of one pass.
struct pass_stats {
    photon_kind kind = photon_kind::caustic;
    std::size_t requested = 0;
    std::size_t stored = 0;
    std::uint64_t emitted = 0;
    std::uint64_t escaped = 0;
    std::uint64_t bounce_limit = 0;
    std::uint64_t opaque_first_hit = 0;
    std::uint64_t non_finite = 0;
    bool skipped = false; ///< the pass did not run (see `note`)
    bool gave_up = false; ///< emission stopped before `requested` were stored (see `note`)
    stream_mode streams = stream_mode::sequential; ///< the random streams the pass used
    unsigned threads = 1;                          ///< the threads it ran on
    std::string note;     ///< why, in a sentence; empty when all went as asked

    /// Photons emitted and not stored.
    [[nodiscard]] std::uint64_t discarded() const noexcept {
        return escaped + bounce_limit + opaque_first_hit + non_finite;
    }
};

/// The photons of one pass and its counts.
template <class Storage>
struct pass_result {
    Storage photons;
    pass_stats stats;
};

/// Both passes.
template <class Storage>
struct shoot_result {
    pass_result<Storage> caustic;
    pass_result<Storage> global;
};

/// The photon tracer over a Scene with the policies of a Bundle (see bundles.hpp).
template <class Scene, class Bundle = spec_bundle>
class photon_tracer {
    static_assert(traceable_scene<Scene>, "photon::photon_tracer: Scene must satisfy photon::traceable_scene");
    static_assert(uniform_random_source<typename Bundle::rng>,
                  "photon::photon_tracer: Bundle::rng must satisfy photon::uniform_random_source");
    static_assert(direction_sampler<typename Bundle::directions, typename Bundle::rng>,
                  "photon::photon_tracer: Bundle::directions must satisfy photon::direction_sampler");
    static_assert(refraction_policy<typename Bundle::refraction>,
                  "photon::photon_tracer: Bundle::refraction must satisfy photon::refraction_policy");
    static_assert(photon_storage<typename Bundle::storage>,
                  "photon::photon_tracer: Bundle::storage must satisfy photon::photon_storage");
    static_assert(flux_policy<typename Bundle::flux>,
                  "photon::photon_tracer: Bundle::flux must satisfy photon::flux_policy");

public:
    using scene_type = Scene;
    using bundle = Bundle;
    using rng_type = typename Bundle::rng;
    using storage_type = typename Bundle::storage;

    /// A tracer over `scene` (kept by reference: it must outlive the tracer).
    explicit photon_tracer(const Scene& scene, tracer_options options = {})
        : scene_(&scene), options_(options), rng_(options.seed) {}

    /// Both passes, caustic first (in sequential mode from one random sequence: the spec's `srand`).
    [[nodiscard]] shoot_result<storage_type> shoot(const shoot_request& request = {}) {
        shoot_result<storage_type> out;
        out.caustic = shoot_caustic(request.caustic);
        out.global = shoot_global(request.global);
        return out;
    }

    /// Stores n caustic photons. Skipped, with a note, when no object is transmissive.
    [[nodiscard]] pass_result<storage_type> shoot_caustic(std::size_t n) {
        if (n > 0 && !scene_->has_transmissive()) {
            pass_result<storage_type> out;
            out.stats.kind = photon_kind::caustic;
            out.stats.requested = n;
            out.stats.skipped = true;
            out.stats.note = "no transmissive object in the scene: the caustic pass is skipped";
            return out;
        }
        return run_pass(photon_kind::caustic, n);
    }

    /// Stores n global photons.
    [[nodiscard]] pass_result<storage_type> shoot_global(std::size_t n) {
        return run_pass(photon_kind::global, n);
    }

    /// Traces one caustic photon from its current position and direction, drawing from rng,
    /// starting at `bounce`. On `path_end::stored` the photon has stuck.
    [[nodiscard]] path_end caustic(photon_t& p, rng_type& rng, int bounce = 0) const {
        (void)rng; // no caustic path draws a random number (refraction policies take none)
        for (;; ++bounce) {
            if (bounce > options_.max_bounce) return path_end::bounce_limit;
            const auto h = scene_->closest_hit(p);
            if (!h) return path_end::escaped;
            const material& m = scene_->material_at(*h);
            if (m.transmissive()) {
                const dvec3 u = p.direction();
                const std::optional<dvec3> t = refraction_.transmit(u, h->normal, m.ior);
                const dvec3 w = t ? *t : reflect(u, h->normal); // TIR: mirror
                p.reset(spawn_origin(*h, w), w);
                continue;
            }
            if (bounce == 0) return path_end::opaque_first_hit;
            return stick(p, *h);
        }
    }

    /// Traces one global photon (Russian roulette at every hit).
    [[nodiscard]] path_end global(photon_t& p, rng_type& rng, int bounce = 0) const {
        for (;; ++bounce) {
            if (bounce > options_.max_bounce) return path_end::bounce_limit;
            const auto h = scene_->closest_hit(p);
            if (!h) return path_end::escaped;
            const material& m = scene_->material_at(*h);
            const double kd = m.kd();
            const double ks = m.ks();
            // Half-open intervals decide the ties the assignment's strict comparisons leave open.
            const double roulette = genrand(rng, 0.0, 1.0);
            const dvec3 u = p.direction();
            dvec3 w;
            if (roulette < kd) {
                w = directions_.diffuse(rng, dvec3(h->normal), u);
                p.set_power(flux_.after_diffuse(p.power(), m));
            } else if (roulette < kd + ks) {
                w = reflect(u, dvec3(h->normal));
                p.set_power(flux_.after_specular(p.power(), m));
            } else {
                return stick(p, *h);
            }
            p.reset(spawn_origin(*h, w), w);
        }
    }

    /// The stream mode `shoot` runs with under these options (never `automatic`).
    [[nodiscard]] stream_mode streams() const noexcept {
        if constexpr (!keyed_random_source<rng_type>) {
            return stream_mode::sequential;
        } else {
            if (options_.streams != stream_mode::automatic) return options_.streams;
            return single_sequence_rng && thread_count() == 1 ? stream_mode::sequential : stream_mode::keyed;
        }
    }
    /// The threads a keyed pass runs on.
    [[nodiscard]] unsigned thread_count() const noexcept {
        return options_.threads == 0 ? hardware_threads() : options_.threads;
    }

    /// The tracer's own random sequence (a sequential `shoot` draws from it).
    [[nodiscard]] rng_type& rng() noexcept { return rng_; }
    [[nodiscard]] const tracer_options& options() const noexcept { return options_; }
    /// The policy objects, to set their parameters (e.g. `refraction().n_outside`).
    [[nodiscard]] typename Bundle::refraction& refraction() noexcept { return refraction_; }
    [[nodiscard]] typename Bundle::directions& directions() noexcept { return directions_; }
    [[nodiscard]] typename Bundle::flux& flux() noexcept { return flux_; }
    [[nodiscard]] const Scene& scene() const noexcept { return *scene_; }

private:
    template <class Hit>
    static path_end stick(photon_t& p, const Hit& h) {
        const dvec3 point(h.point);
        if (!is_finite(point) || !is_finite(p.power())) return path_end::non_finite;
        p.stick(point, h.surface);
        return path_end::stored;
    }

    static constexpr bool single_sequence_rng = requires { requires rng_type::single_sequence; };

    pass_result<storage_type> run_pass(photon_kind kind, std::size_t n) {
        pass_result<storage_type> out;
        pass_stats& stats = out.stats;
        stats.kind = kind;
        stats.requested = n;
        stats.streams = streams();
        stats.threads = stats.streams == stream_mode::keyed ? thread_count() : 1;
        const auto& lights = scene_->lights();
        if (n == 0) return out;
        if (lights.empty()) {
            stats.skipped = true;
            stats.note = "the scene has no light: no photon is emitted";
            return out;
        }
        out.photons.reserve(n);
        const std::vector<std::size_t> shares = flux_.shares(lights, n);
        std::vector<photon_t> batch;
        for (std::size_t k = 0; k < lights.size(); ++k) {
            const light& source = lights[k];
            const std::size_t share = shares[k];
            batch.clear();
            batch.reserve(share);
            std::uint64_t emitted = 0;
            if constexpr (keyed_random_source<rng_type>) {
                if (stats.streams == stream_mode::keyed)
                    emitted = emit_keyed(kind, static_cast<std::uint32_t>(k), share, stats, batch,
                                         out.photons.size());
                else
                    emitted = emit_sequential(kind, source, share, stats, batch, out.photons.size());
            } else {
                emitted = emit_sequential(kind, source, share, stats, batch, out.photons.size());
            }
            stats.emitted += emitted;
            for (photon_t& p : batch) {
                p.set_power(flux_.finish(p.power(), emitted));
                out.photons.push_back(p);
            }
        }
        stats.stored = out.photons.size();
        return out;
    }

    /// True (and a note in stats) when a light that emitted `emitted` photons, `stored` of which
    /// stuck, must stop before emitting the next.
    bool give_up(pass_stats& stats, const light& source, std::size_t share, std::size_t stored,
                 std::uint64_t emitted) const {
        const std::uint64_t cap = options_.max_emitted_per_photon * std::max<std::uint64_t>(share, 1);
        if (!((emitted >= options_.give_up_after && stored == 0) || emitted >= cap)) [[likely]]
            return false;
        note_give_up(stats, source, share, stored, emitted);
        return true;
    }

    static void note_give_up(pass_stats& stats, const light& source, std::size_t share, std::size_t stored,
                             std::uint64_t emitted) {
        stats.gave_up = true;
        stats.note = "light '" + source.name + "' stored " + std::to_string(stored) + " of " +
                     std::to_string(share) + " photons in " + std::to_string(emitted) +
                     " emitted; emission stopped";
    }

    void report(photon_kind kind, const pass_stats& stats, std::size_t stored, std::uint64_t emitted) const {
        if (options_.progress) options_.progress({kind, stored, stats.requested, stats.emitted + emitted});
    }

    /// The assignment's loop: one generator, photons in emission order. Returns photons emitted.
    std::uint64_t emit_sequential(photon_kind kind, const light& source, std::size_t share, pass_stats& stats,
                                  std::vector<photon_t>& batch, std::size_t stored_before) {
        std::uint64_t emitted = 0;
        constexpr std::uint64_t report_every = 1u << 15;
        while (batch.size() < share) {
            if (give_up(stats, source, share, batch.size(), emitted)) break;
            ++emitted;
            photon_t p(source.location, directions_.emit(rng_), flux_.emitted_power(source));
            const path_end end = kind == photon_kind::caustic ? caustic(p, rng_) : global(p, rng_);
            count(stats, end);
            if (end == path_end::stored) batch.push_back(p);
            if (emitted % report_every == 0) report(kind, stats, stored_before + batch.size(), emitted);
        }
        return emitted;
    }

    /// Keyed emission for light k: batches of consecutive indices traced in parallel, then taken
    /// in index order exactly as the sequential loop would take them. Returns photons emitted.
    std::uint64_t emit_keyed(photon_kind kind, std::uint32_t k, std::size_t share, pass_stats& stats,
                             std::vector<photon_t>& batch, std::size_t stored_before) const
        requires keyed_random_source<rng_type>
    {
        const light& source = scene_->lights()[k];
        const unsigned threads = stats.threads;
        const std::uint64_t pass_bit = kind == photon_kind::global ? (std::uint64_t(1) << 63) : 0;
        const std::uint64_t cap = options_.max_emitted_per_photon * std::max<std::uint64_t>(share, 1);
        constexpr std::size_t chunk = 512;                          // indices a thread takes at a time
        constexpr std::size_t largest_batch = std::size_t(1) << 18; // 256 KB of outcomes
        // Outcome of each index of the batch; the photons that stuck, per chunk, in index order
        // (only those are kept: most caustic photons are discarded); and each chunk's counts.
        std::vector<path_end> ends;
        std::vector<std::vector<photon_t>> kept;
        std::vector<pass_stats> tallies;
        std::uint64_t emitted = 0; // photons taken, in index order; the next index is `emitted`
        while (batch.size() < share) {
            if (give_up(stats, source, share, batch.size(), emitted)) break;
            // How many to trace: what is still needed at the storage rate seen so far, plus 5%.
            std::uint64_t size = options_.batch;
            if (size == 0) {
                const std::uint64_t missing = share - batch.size();
                const double rate = emitted > 0 && !batch.empty() ? double(batch.size()) / double(emitted) : 0.0;
                const double wanted = rate > 0.0 ? double(missing) / rate * 1.05 + double(chunk)
                                                 : double(std::max<std::uint64_t>(missing, 4096));
                // At least a chunk a thread, at most largest_batch unless the threads need more.
                const double least = double(chunk * threads);
                size = static_cast<std::uint64_t>(
                    std::clamp(wanted, least, std::max(least, double(largest_batch))));
            }
            size = std::min(size, cap - emitted);
            if (batch.empty() && emitted < options_.give_up_after)
                size = std::min(size, options_.give_up_after - emitted);
            ends.resize(static_cast<std::size_t>(size));
            const std::size_t chunks = (ends.size() + chunk - 1) / chunk;
            if (kept.size() < chunks) kept.resize(chunks);
            tallies.assign(chunks, pass_stats{});
            const std::uint64_t first = emitted;
            parallel_for(ends.size(), threads, chunk, [&](std::size_t begin, std::size_t end) {
                // Fill a local vector (the chunk's old buffer, for its capacity) and hand it back at
                // the end: neighbouring chunks' vector headers share cache lines, and writing them
                // at every stored photon from two threads would bounce those lines between cores.
                std::vector<photon_t> mine;
                mine.swap(kept[begin / chunk]);
                mine.clear();
                pass_stats tally;
                for (std::size_t j = begin; j < end; ++j) {
                    rng_type rng = rng_type::keyed(options_.seed, k, pass_bit | (first + j));
                    photon_t p(source.location, directions_.emit(rng), flux_.emitted_power(source));
                    const path_end e = kind == photon_kind::caustic ? caustic(p, rng) : global(p, rng);
                    ends[j] = e;
                    count(tally, e);
                    if (e == path_end::stored) mine.push_back(p);
                }
                kept[begin / chunk].swap(mine);
                tallies[begin / chunk] = tally;
            });
            // Take the outcomes in index order, as the sequential loop would; drop what is past
            // the share's last photon. A chunk that cannot complete the share nor cross a give-up
            // bound is taken whole; otherwise index by index.
            bool stopped = false;
            for (std::size_t c = 0; c < chunks && !stopped && batch.size() < share; ++c) {
                const std::size_t begin = c * chunk, end = std::min(ends.size(), begin + chunk);
                const std::uint64_t n = end - begin;
                const std::vector<photon_t>& mine = kept[c];
                if (batch.size() + mine.size() < share && emitted + n <= cap &&
                    (!batch.empty() || emitted + n <= options_.give_up_after)) {
                    const pass_stats& t = tallies[c];
                    stats.escaped += t.escaped;
                    stats.bounce_limit += t.bounce_limit;
                    stats.opaque_first_hit += t.opaque_first_hit;
                    stats.non_finite += t.non_finite;
                    batch.insert(batch.end(), mine.begin(), mine.end());
                    emitted += n;
                    continue;
                }
                std::size_t taken = 0;
                for (std::size_t j = begin; j < end; ++j) {
                    if (batch.size() == share) break;
                    if (give_up(stats, source, share, batch.size(), emitted)) {
                        stopped = true;
                        break;
                    }
                    ++emitted;
                    count(stats, ends[j]);
                    if (ends[j] == path_end::stored) batch.push_back(mine[taken++]);
                }
            }
            if (stopped) break;
            report(kind, stats, stored_before + batch.size(), emitted);
        }
        return emitted;
    }

    static void count(pass_stats& stats, path_end end) noexcept {
        switch (end) {
        case path_end::stored: break;
        case path_end::escaped: ++stats.escaped; break;
        case path_end::bounce_limit: ++stats.bounce_limit; break;
        case path_end::opaque_first_hit: ++stats.opaque_first_hit; break;
        case path_end::non_finite: ++stats.non_finite; break;
        }
    }

    const Scene* scene_;
    tracer_options options_;
    rng_type rng_;
    [[no_unique_address]] typename Bundle::directions directions_{};
    [[no_unique_address]] typename Bundle::refraction refraction_{};
    [[no_unique_address]] typename Bundle::flux flux_{};
};

} // namespace photon
