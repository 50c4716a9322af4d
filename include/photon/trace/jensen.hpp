#pragma once
/// \file
/// `jensen_tracer<Scene, Bsdf>`: the physical photon pass of photon mapping (Jensen 2001, ch. 5;
/// rendering-notes, "Photon maps"): `jensen_events` over the one walk (walk.hpp), emitted by
/// `emit_photons` (emission.hpp). Photons leave each point light uniformly over the sphere (an
/// isotropic point: intensity Phi / 4 pi) and follow the BSDF: a global photon deposits at every
/// diffuse event and goes on, reflecting and transmitting as the material says, until Russian
/// roulette absorbs it. Two passes, each with its own streams:
/// - `shoot_caustic(n)` fills the caustic map (L S+ D) with n deposits;
/// - `shoot_global(n)` fills the global map (every deposit, direct ones included) with n.
/// Lights share n in proportion to their power; each light takes the first deposits of its share
/// by photon index (the last photon's later deposits past the share are dropped, as emission.hpp's
/// "first N records" rule does), and every deposit of light k carries Phi_k x (the path's BSDF
/// weights) / the photons light k emitted. So the map's total power estimates Phi times the
/// expected number of diffuse hits of a photon: Phi / (1 - a) in a closed room of albedo a.
/// Streams: photon i of light k draws only from `pcg32::keyed(stream_id{seed, k, pass, 0, i})`, so
/// the maps are the same bits for any thread count. Give-up bounds as emission.hpp's: a light stops,
/// with a note, after `give_up_after` photons with no deposit or `max_emitted_per_record` times its
/// share.
#include <photon/core/deposit.hpp>
#include <photon/core/photon.hpp>
#include <photon/random/directions.hpp>
#include <photon/random/keys.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/batch_sharing.hpp>
#include <photon/trace/bsdf.hpp>
#include <photon/trace/emission.hpp>
#include <photon/trace/flux.hpp>
#include <photon/trace/jensen_events.hpp>
#include <photon/trace/pass_stats.hpp>
#include <photon/trace/walk.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace photon {

/// Settings of a Jensen pass.
struct jensen_options {
    std::uint64_t seed = 1; ///< the run's seed (stream_id::seed)
    int max_bounce = 50;  ///< events 0..max_bounce happen; a longer path ends (bounce_limit)
    unsigned threads = 1; ///< 0: every hardware thread
    std::uint64_t give_up_after = 1'000'000;       ///< a light with no deposit after this many stops
    std::uint64_t max_emitted_per_record = 10'000; ///< a light stops after this many times its share
    batch_sharing* sharing = nullptr; ///< the processes sharing every batch (batch_sharing.hpp); null: alone
};

/// A photon map's deposits and the counts of the pass that made it (`stats.stored`: deposits).
struct jensen_result {
    std::vector<deposit> deposits; ///< in light order, then photon index order
    pass_stats stats;              ///< the pass's counts
};

/// Both maps.
struct jensen_maps {
    jensen_result caustic; ///< L S+ D
    jensen_result global;  ///< every deposit
};

/// The Jensen photon pass over a scene (kept by reference).
template <traceable_scene Scene, class Bsdf = course_bsdf>
class jensen_tracer {
    static_assert(bsdf_policy<Bsdf>, "photon::jensen_tracer: Bsdf must satisfy photon::bsdf_policy");

public:
    /// A pass over `scene` (it must outlive the tracer) with a BSDF model.
    explicit jensen_tracer(const Scene& scene, jensen_options options = {}, Bsdf bsdf = {})
        : scene_(&scene), options_(options), bsdf_(std::move(bsdf)) {}

    /// Both maps, caustic first.
    [[nodiscard]] jensen_maps shoot(std::size_t caustic, std::size_t global) const {
        return {shoot_caustic(caustic), shoot_global(global)};
    }

    /// The caustic map: skipped, with a note, when no material has a mirror or dielectric lobe (by
    /// `course_bsdf::probabilities`, when the scene lists its materials).
    [[nodiscard]] jensen_result shoot_caustic(std::size_t n) const {
        if (n > 0 && !has_specular()) {
            jensen_result out;
            out.stats.kind = photon_kind::caustic;
            out.stats.requested = n;
            out.stats.skipped = true;
            out.stats.note = "no material reflects or transmits specularly: the caustic map is empty";
            return out;
        }
        return run(photon_kind::caustic, n);
    }

    /// The global map.
    [[nodiscard]] jensen_result shoot_global(std::size_t n) const { return run(photon_kind::global, n); }

    /// Traces photon `index` of light k of a pass as the pass does, handing each deposit (power
    /// not yet divided by the photons emitted) to `sink(const deposit&)`; returns how it ended.
    template <class Sink>
    path_end trace(photon_kind map, std::uint32_t k, std::uint64_t index, Sink&& sink) const {
        struct adapter {
            Sink& f;
            void push_back(const deposit& d) { f(d); }
        } out{sink};
        pcg32 rng = pcg32::keyed(id(map, k, index));
        const light& source = scene_->lights()[k];
        photon_t p(source.location, physical_directions{}.emit(rng), physical_flux{}.emitted_power(source));
        return walk(*scene_, p, rng, events(map), out, options_.max_bounce);
    }

    /// The settings.
    [[nodiscard]] const jensen_options& options() const noexcept { return options_; }
    /// The BSDF model.
    [[nodiscard]] const Bsdf& bsdf() const noexcept { return bsdf_; }

private:
    [[nodiscard]] jensen_events<Bsdf> events(photon_kind map) const { return {bsdf_, map}; }

    [[nodiscard]] stream_id id(photon_kind map, std::uint32_t k, std::uint64_t index) const noexcept {
        return {options_.seed, k, map == photon_kind::caustic ? stream_pass::caustic : stream_pass::global, 0, index};
    }

    [[nodiscard]] bool has_specular() const {
        if constexpr (requires { scene_->materials(); }) {
            for (const material& m : scene_->materials()) {
                const lobe_probabilities p = course_bsdf::probabilities(m);
                if (p.mirror > 0.0 || p.dielectric > 0.0) return true;
            }
            return false;
        } else {
            return true;
        }
    }

    [[nodiscard]] jensen_result run(photon_kind map, std::size_t n) const {
        jensen_result out;
        out.stats.kind = map;
        out.stats.requested = n;
        out.stats.streams = stream_mode::keyed;
        out.stats.threads = options_.threads == 0 ? hardware_threads() : options_.threads;
        const auto& lights = scene_->lights();
        if (n == 0) return out;
        if (lights.empty()) {
            out.stats.skipped = true;
            out.stats.note = "the scene has no light: no photon is emitted";
            return out;
        }
        const physical_flux flux;
        const physical_directions directions;
        const emission_settings settings{
            .seed = options_.seed,
            .pass = map == photon_kind::caustic ? stream_pass::caustic : stream_pass::global,
            .streams = stream_mode::keyed,
            .threads = options_.threads,
            .give_up_after = options_.give_up_after,
            .max_emitted_per_record = options_.max_emitted_per_record,
            .sharing = options_.sharing};
        const jensen_events<Bsdf> policy = events(map);
        pcg32 unused(options_.seed); // keyed streams only: the sequential generator is never drawn
        out.deposits.reserve(n);
        emit_photons<deposit>(
            lights, first_records(flux.shares(lights, n)), settings, directions, flux, unused, out.stats,
            [&](photon_t& p, pcg32& rng, std::vector<deposit>& records) {
                return walk(*scene_, p, rng, policy, records, options_.max_bounce);
            },
            [&](std::size_t, const std::vector<deposit>& records, std::uint64_t emitted) {
                // Power = Phi_k x weights / emitted (Jensen 2001, 5.1.1).
                const double inv = emitted > 0 ? 1.0 / double(emitted) : 0.0;
                for (deposit d : records) {
                    d.power = glm::vec3(glm::dvec3(d.power) * inv);
                    out.deposits.push_back(d);
                }
            });
        return out;
    }

    const Scene* scene_;
    jensen_options options_;
    Bsdf bsdf_;
};

} // namespace photon
