#pragma once
/// \file
/// `photon_tracer<Scene, Bundle>`: the assignment's photon pass. `shoot()` emits caustic and
/// global photons from every light until the requested number of each kind has stuck;
/// `caustic()` and `global()` trace one photon, as spec-notes specifies (the two rules are event
/// policies over the one path walk: spec_events.hpp, walk.hpp):
/// - caustic: light -> transmissive+ -> opaque surface. A photon refracts through every
///   transmissive object it meets (mirrored on total internal reflection) and sticks on the first
///   opaque surface after at least one bounce; an opaque first hit discards it;
/// - global: at each hit, Russian roulette on r = genrand(0, 1): r < Kd diffuse bounce,
///   Kd <= r < Kd + Ks mirror bounce, otherwise it sticks. Global photons never transmit.
/// Both discard a photon that escapes the scene or passes `max_bounce` bounces. No stored photon
/// has a NaN or infinite coordinate, and no scene can make `shoot()` loop forever.
/// `shoot_with` and `trace_pass` run a pass with any other event policy (event_policy.hpp) over
/// the same emission (emission.hpp): the same streams, bounds and order.
///
/// Random streams and threads (`tracer_options::streams`, `threads`):
/// - sequential: one generator, seeded once with `seed`, drawn in emission order, caustic pass
///   first: the assignment's single `srand(seed)` sequence. Inherently serial: it runs on one
///   thread whatever `threads` says.
/// - keyed: photon i of light k draws only from `Rng::keyed(stream_id{seed, k, pass, 0, i})`
///   (random/keys.hpp; the global pass's keys are those of index i + 2^63), so its path does not depend on the thread that traces it. Photons are traced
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
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/batch_sharing.hpp>
#include <photon/trace/bundles.hpp>
#include <photon/trace/emission.hpp>
#include <photon/trace/event_policy.hpp>
#include <photon/trace/pass_stats.hpp>
#include <photon/trace/spec_events.hpp>
#include <photon/trace/walk.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace photon {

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
    /// Keyed runs: the processes that share every batch (batch_sharing.hpp); null: this one alone.
    batch_sharing* sharing = nullptr;
};

/// How many photons of each kind to store.
struct shoot_request {
    std::size_t caustic = 250'000;
    std::size_t global = 250'000;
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
        return shoot_with(photon_kind::caustic, n, caustic_policy());
    }

    /// Stores n global photons.
    [[nodiscard]] pass_result<storage_type> shoot_global(std::size_t n) {
        return shoot_with(photon_kind::global, n, global_policy());
    }

    /// A pass of `kind` (its streams, emission order and stats) that stores n photons decided by
    /// a custom event policy over `photon_t` records (event_policy.hpp), e.g. a spec rule wrapped
    /// in another: the lights' shares, streams, give-up bounds and order are the spec passes'.
    template <class Policy>
    [[nodiscard]] pass_result<storage_type> shoot_with(photon_kind kind, std::size_t n, const Policy& policy) {
        pass_result<storage_type> out;
        out.photons.reserve(n);
        out.stats = trace_pass<photon_t>(kind, n, policy, [&](std::size_t, std::vector<photon_t>& records,
                                                              std::uint64_t emitted) {
            const auto finish = [&](const photon_t& p) {
                photon_t q = p;
                q.set_power(flux_.finish(p.power(), emitted));
                return q;
            };
            if constexpr (requires { out.photons.append(records, 1u, finish); }) {
                out.photons.append(records, thread_count(), finish);
            } else {
                for (const photon_t& p : records) out.photons.push_back(finish(p));
            }
        });
        return out;
    }

    /// The general pass: n records of type Record in all (shared among the lights by the flux
    /// policy, the first of each light's share by index), each path walked with `policy`;
    /// `take(light, records, emitted)` gets each light's records (see emission.hpp). Returns the
    /// counts; `pass_stats::kind` is `kind`, whose stream pass it uses.
    template <class Record, class Policy, class Take>
    pass_stats trace_pass(photon_kind kind, std::size_t n, const Policy& policy, Take&& take) {
        if (n == 0 || scene_->lights().empty()) return trace_pass<Record>(kind, {}, policy, take, 0, n);
        return trace_pass<Record>(kind, first_records(flux_.shares(scene_->lights(), n)), policy,
                                  std::forward<Take>(take), 0, n);
    }

    /// The most general pass: light k emits until `rules[k]` stops it (emission.hpp), in the
    /// streams of (`kind`, `iteration`); `requested` is what `pass_stats` and progress reports
    /// call the target. A scene with no light emits nothing, with a note.
    template <class Record, class Policy, class Take>
    pass_stats trace_pass(photon_kind kind, const std::vector<stop_rule>& rules, const Policy& policy, Take&& take,
                          std::uint64_t iteration, std::size_t requested) {
        pass_stats stats;
        stats.kind = kind;
        stats.requested = requested;
        stats.streams = streams();
        stats.threads = stats.streams == stream_mode::keyed ? thread_count() : 1;
        if (rules.empty()) {
            if (requested > 0 && scene_->lights().empty()) {
                stats.skipped = true;
                stats.note = "the scene has no light: no photon is emitted";
            }
            return stats;
        }
        const emission_settings settings{
            .seed = options_.seed,
            .pass = kind == photon_kind::global ? stream_pass::global : stream_pass::caustic,
            .iteration = iteration,
            .streams = stats.streams,
            .threads = stats.threads,
            .batch = options_.batch,
            .give_up_after = options_.give_up_after,
            .max_emitted_per_record = options_.max_emitted_per_photon,
            .progress = options_.progress,
            .sharing = options_.sharing,
        };
        const auto path = [&](photon_t& p, rng_type& rng, std::vector<Record>& out) {
            return walk(p, rng, policy, out);
        };
        emit_photons<Record>(scene_->lights(), rules, settings, directions_, flux_, rng_, stats, path,
                             std::forward<Take>(take));
        return stats;
    }

    /// Traces one caustic photon from its current position and direction, drawing from rng,
    /// starting at `bounce`. On `path_end::stored` the photon has stuck.
    [[nodiscard]] path_end caustic(photon_t& p, rng_type& rng, int bounce = 0) const {
        no_records none;
        return walk(p, rng, caustic_policy(), none, bounce);
    }

    /// Traces one global photon (Russian roulette at every hit).
    [[nodiscard]] path_end global(photon_t& p, rng_type& rng, int bounce = 0) const {
        no_records none;
        return walk(p, rng, global_policy(), none, bounce);
    }

    /// Walks one photon through the scene with any event policy, recording into `out`, starting
    /// at `bounce` (walk.hpp; the tracer's `max_bounce`).
    template <class Policy, class Sink>
    path_end walk(photon_t& p, rng_type& rng, const Policy& policy, Sink& out, int bounce = 0) const {
        return photon::walk(*scene_, p, rng, policy, out, options_.max_bounce, path_state{.bounce = bounce});
    }

    /// The spec caustic rule over this tracer's refraction policy (spec_events.hpp).
    [[nodiscard]] caustic_events<typename Bundle::refraction> caustic_policy() const noexcept {
        return {&refraction_};
    }
    /// The spec global rule (roulette) over this tracer's direction and flux policies.
    [[nodiscard]] roulette_events<typename Bundle::directions, typename Bundle::flux> global_policy() const noexcept {
        return {&directions_, &flux_};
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
    static constexpr bool single_sequence_rng = requires { requires rng_type::single_sequence; };

    const Scene* scene_;
    tracer_options options_;
    rng_type rng_;
    [[no_unique_address]] typename Bundle::directions directions_{};
    [[no_unique_address]] typename Bundle::refraction refraction_{};
    [[no_unique_address]] typename Bundle::flux flux_{};
};

} // namespace photon
