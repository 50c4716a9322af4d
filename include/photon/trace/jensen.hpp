#pragma once
/// \file
/// `jensen_tracer<Scene, Bsdf>`: the physical photon pass of photon mapping (Jensen 2001, ch. 5;
/// rendering-notes, "Photon maps"). Photons leave each point light uniformly over the sphere
/// (an isotropic point: intensity Phi / 4 pi) and follow the BSDF (jensen_events.hpp): a global
/// photon deposits at every diffuse event and goes on, reflecting and transmitting as the material
/// says, until Russian roulette absorbs it. Two passes, each with its own streams:
/// - `shoot_caustic(n)` fills the caustic map (L S+ D) with at least n deposits;
/// - `shoot_global(n)` fills the global map (every deposit: direct ones included) with at least n.
/// A pass emits photons until its map holds n deposits; it keeps every deposit of the photon that
/// reached n (so it may hold a few more: never a path cut in two). Lights share n in proportion
/// to their power, and every deposit of light k carries Phi_k x (the path's BSDF weights) / the
/// photons light k emitted, so the map's total power estimates Phi_k times the expected number of
/// diffuse hits of a photon: Phi / (1 - a) in a closed room of albedo a.
/// Streams: photon i of light k of a pass draws only from `pcg32::keyed(seed, k, tag | i)` (tag:
/// the pass, in the top two bits of the index), batches are traced on `threads` threads and taken
/// in index order, so the maps are the same bits for any thread count.
/// Give-up bounds as the spec tracer's: a pass stops a light's share, with a note, when it emitted
/// `give_up_after` photons with no deposit or `max_emitted_per_deposit` times its share.
#include <photon/core/deposit.hpp>
#include <photon/core/parallel.hpp>
#include <photon/random/directions.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/bsdf.hpp>
#include <photon/trace/flux.hpp>
#include <photon/trace/jensen_events.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace photon {

/// Settings of a Jensen pass.
struct jensen_options {
    std::uint64_t seed = 1;
    int max_bounce = 50; ///< a path stops (bounce_limit) after max_bounce + 1 hits
    unsigned threads = 1; ///< 0: every hardware thread
    std::uint64_t give_up_after = 1'000'000;
    std::uint64_t max_emitted_per_deposit = 10'000;
};

/// Counts of one pass.
struct jensen_stats {
    jensen_map map = jensen_map::global;
    std::size_t requested = 0;
    std::size_t deposits = 0;
    std::uint64_t emitted = 0;
    std::uint64_t absorbed = 0;
    std::uint64_t escaped = 0;
    std::uint64_t bounce_limit = 0;
    std::uint64_t non_finite = 0;
    bool skipped = false;
    bool gave_up = false;
    std::string note; ///< why it was skipped or gave up
};

/// A photon map's deposits and the counts of the pass that made it.
struct jensen_result {
    std::vector<deposit> deposits;
    jensen_stats stats;
};

/// Both maps.
struct jensen_maps {
    jensen_result caustic;
    jensen_result global;
};

/// The Jensen photon pass over a scene (kept by reference).
template <traceable_scene Scene, class Bsdf = course_bsdf>
class jensen_tracer {
    static_assert(bsdf_policy<Bsdf>, "photon::jensen_tracer: Bsdf must satisfy photon::bsdf_policy");

public:
    explicit jensen_tracer(const Scene& scene, jensen_options options = {}, Bsdf bsdf = {})
        : scene_(&scene), options_(options), bsdf_(bsdf) {}

    /// Both maps, caustic first.
    [[nodiscard]] jensen_maps shoot(std::size_t caustic, std::size_t global) const {
        return {shoot_caustic(caustic), shoot_global(global)};
    }

    /// The caustic map: skipped, with a note, when no material has a mirror or dielectric lobe.
    [[nodiscard]] jensen_result shoot_caustic(std::size_t n) const {
        if (n > 0 && !has_specular()) {
            jensen_result out;
            out.stats.map = jensen_map::caustic;
            out.stats.requested = n;
            out.stats.skipped = true;
            out.stats.note = "no material reflects or transmits specularly: the caustic map is empty";
            return out;
        }
        return run(jensen_map::caustic, n);
    }

    /// The global map.
    [[nodiscard]] jensen_result shoot_global(std::size_t n) const { return run(jensen_map::global, n); }

    /// Traces photon `index` of light k of a pass, as the pass does, handing each deposit (power not
    /// yet divided by the photons emitted) to `sink`.
    template <class Sink>
    jensen_end trace(jensen_map map, std::uint32_t k, std::uint64_t index, Sink&& sink) const {
        pcg32 rng = pcg32::keyed(options_.seed, k, tag(map) | index);
        const light& source = scene_->lights()[k];
        jensen_path path;
        path.position = source.location;
        path.direction = uniform_sphere(rng);
        path.power = source.emissivity;
        return jensen_walk(*scene_, jensen_events<Bsdf>{bsdf_, map}, path, rng, options_.max_bounce, sink);
    }

    [[nodiscard]] const jensen_options& options() const noexcept { return options_; }
    [[nodiscard]] const Bsdf& bsdf() const noexcept { return bsdf_; }

private:
    static constexpr std::uint64_t tag(jensen_map map) noexcept {
        return map == jensen_map::caustic ? (std::uint64_t(1) << 62) : (std::uint64_t(3) << 62);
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

    /// What a chunk of consecutive photons left: their deposits in order, how many each left,
    /// and how their paths ended.
    struct chunk_out {
        std::vector<deposit> deposits;
        std::vector<std::uint32_t> per_photon;
        std::vector<jensen_end> ends;
        jensen_stats tally;
    };

    static void count(jensen_stats& s, jensen_end e) noexcept {
        switch (e) {
        case jensen_end::absorbed: ++s.absorbed; break;
        case jensen_end::escaped: ++s.escaped; break;
        case jensen_end::bounce_limit: ++s.bounce_limit; break;
        case jensen_end::non_finite: ++s.non_finite; break;
        }
    }

    [[nodiscard]] jensen_result run(jensen_map map, std::size_t n) const {
        jensen_result out;
        out.stats.map = map;
        out.stats.requested = n;
        const auto& lights = scene_->lights();
        if (n == 0) return out;
        if (lights.empty()) {
            out.stats.skipped = true;
            out.stats.note = "the scene has no light: no photon is emitted";
            return out;
        }
        const std::vector<std::size_t> shares = physical_flux{}.shares(lights, n);
        for (std::uint32_t k = 0; k < lights.size(); ++k) shoot_light(map, k, shares[k], out);
        out.stats.deposits = out.deposits.size();
        return out;
    }

    /// Light k's share: photons in index order until `share` deposits, then power / emitted.
    void shoot_light(jensen_map map, std::uint32_t k, std::size_t share, jensen_result& out) const {
        const std::size_t first_deposit = out.deposits.size();
        const unsigned threads = options_.threads == 0 ? hardware_threads() : options_.threads;
        const std::uint64_t cap = options_.max_emitted_per_deposit * std::max<std::size_t>(share, 1);
        constexpr std::size_t chunk = 256;
        std::vector<chunk_out> chunks;
        std::uint64_t emitted = 0;
        std::size_t stored = 0;
        bool stop = false;
        const auto give_up = [&]() {
            if (!((emitted >= options_.give_up_after && stored == 0) || emitted >= cap)) return false;
            out.stats.gave_up = true;
            out.stats.note = "light '" + scene_->lights()[k].name + "' left " + std::to_string(stored) + " of " +
                             std::to_string(share) + " deposits in " + std::to_string(emitted) +
                             " photons emitted; emission stopped";
            return true;
        };
        while (stored < share && !stop) {
            if (give_up()) break;
            // As many photons as the deposits still missing need at the rate seen so far, plus 5%.
            const double rate = emitted > 0 && stored > 0 ? double(stored) / double(emitted) : 0.0;
            const double missing = double(share - stored);
            double wanted = rate > 0.0 ? missing / rate * 1.05 + chunk : std::max(missing, 4096.0);
            wanted = std::clamp(wanted, double(chunk * threads), double(std::max<std::size_t>(chunk * threads, 1u << 17)));
            std::uint64_t size = std::min<std::uint64_t>(static_cast<std::uint64_t>(wanted), cap - emitted);
            if (stored == 0 && emitted < options_.give_up_after)
                size = std::min<std::uint64_t>(size, options_.give_up_after - emitted);
            const std::size_t count_chunks = (size + chunk - 1) / chunk;
            chunks.assign(count_chunks, chunk_out{});
            const std::uint64_t base = emitted;
            parallel_for(static_cast<std::size_t>(size), threads, chunk, [&](std::size_t begin, std::size_t end) {
                chunk_out& mine = chunks[begin / chunk];
                for (std::size_t j = begin; j < end; ++j) {
                    const std::size_t before = mine.deposits.size();
                    const jensen_end e =
                        trace(map, k, base + j, [&mine](const deposit& d) { mine.deposits.push_back(d); });
                    count(mine.tally, e);
                    mine.ends.push_back(e);
                    mine.per_photon.push_back(static_cast<std::uint32_t>(mine.deposits.size() - before));
                }
            });
            // Take the photons in index order; whole chunks while no bound falls inside.
            for (chunk_out& c : chunks) {
                const std::uint64_t photons = c.per_photon.size();
                if (stored + c.deposits.size() < share && emitted + photons <= cap &&
                    (stored > 0 || !c.deposits.empty() || emitted + photons <= options_.give_up_after)) {
                    out.deposits.insert(out.deposits.end(), c.deposits.begin(), c.deposits.end());
                    stored += c.deposits.size();
                    emitted += photons;
                    add(out.stats, c.tally);
                    continue;
                }
                // Photon by photon, checking the bounds before each.
                std::size_t at = 0;
                for (std::size_t i = 0; i < c.per_photon.size(); ++i) {
                    if (stored >= share) break;
                    if (give_up()) {
                        stop = true;
                        break;
                    }
                    out.deposits.insert(out.deposits.end(), c.deposits.begin() + std::ptrdiff_t(at),
                                        c.deposits.begin() + std::ptrdiff_t(at + c.per_photon[i]));
                    at += c.per_photon[i];
                    stored += c.per_photon[i];
                    count(out.stats, c.ends[i]);
                    ++emitted;
                }
                if (stored >= share || stop) break;
            }
        }
        out.stats.emitted += emitted;
        // Power = Phi_k x weights / emitted (Jensen 2001, 5.1.1).
        const double inv = emitted > 0 ? 1.0 / double(emitted) : 0.0;
        for (std::size_t i = first_deposit; i < out.deposits.size(); ++i)
            out.deposits[i].power = glm::vec3(glm::dvec3(out.deposits[i].power) * inv);
    }

    static void add(jensen_stats& to, const jensen_stats& from) noexcept {
        to.absorbed += from.absorbed;
        to.escaped += from.escaped;
        to.bounce_limit += from.bounce_limit;
        to.non_finite += from.non_finite;
    }

    const Scene* scene_;
    jensen_options options_;
    Bsdf bsdf_;
};

} // namespace photon
