#pragma once
/// \file
/// `emit_photons`: emission, written once for every kind of photon pass. Light by light (in scene
/// order) it emits photons (at the light, in a direction from the direction sampler, with the flux
/// policy's emitted power), hands each to a path function (a walk with an event policy) that
/// appends 0, 1 or many records to a buffer, and collects the records in emission-index order
/// until the light's `stop_rule` is met ("the first N records by index", the spec's "N stored"; or
/// a number of photons emitted) or a give-up bound stops it.
///
/// Random streams (`emission_settings::streams`):
/// - sequential: one generator (the caller's), drawn in emission order on one thread;
/// - keyed: photon i of light k draws only from `Rng::keyed(stream_id{seed, k, pass, iteration,
///   i})`. Batches of consecutive indices are traced on `threads` threads, each path's outcome
///   (its end and its records) is kept, and the outcomes are taken in index order exactly as the
///   sequential loop takes them; what is traced past the stop is dropped. So the records, their
///   order, their bits and every count in `pass_stats` are the same for any thread count and any
///   batch size.
/// - keyed and shared (`emission_settings::sharing`, batch_sharing.hpp): each process traces only
///   its contiguous share of each batch's chunks and the outcomes and records are exchanged as
///   bytes (4 bytes an outcome, then the records' bytes), so every process takes the same outcomes
///   in the same index order: the same records, bits and counts as one process. Records must be
///   trivially copyable. When the sharing keeps the records at process 0 only, the other
///   processes count what they take and `take` gets no records there (the same counts, photon
///   number and stats). Without `sharing` the loop is the one-process loop.
/// Give-up bounds (both count emitted photons by index, in both modes, so they hold alike): a
/// light whose rule asks for N records stops when it has emitted `give_up_after` photons and
/// recorded none, or `max_emitted_per_record * max(N, 1)` photons; `pass_stats::note` says so.
/// A rule with no record target (N unlimited) has no give-up bound: its photon count ends it.
#include <photon/core/parallel.hpp>
#include <photon/core/photon.hpp>
#include <photon/random/direction_sampler.hpp>
#include <photon/random/keys.hpp>
#include <photon/random/uniform_random_source.hpp>
#include <photon/scene/material.hpp>
#include <photon/trace/batch_sharing.hpp>
#include <photon/trace/flux_policy.hpp>
#include <photon/trace/pass_stats.hpp>
#include <photon/trace/shared_batch.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace photon {

/// When a light stops emitting: at `records` records taken or `photons` photons emitted,
/// whichever comes first (at least one must be finite).
struct stop_rule {
    static constexpr std::uint64_t unlimited = std::numeric_limits<std::uint64_t>::max();
    std::uint64_t records = unlimited; ///< the first `records` records by index are taken
    std::uint64_t photons = unlimited; ///< at most this many photons are emitted
};

/// One `stop_rule` a light: the first shares[k] records of light k (the spec's N stored).
[[nodiscard]] inline std::vector<stop_rule> first_records(const std::vector<std::size_t>& shares) {
    std::vector<stop_rule> rules;
    rules.reserve(shares.size());
    for (const std::size_t s : shares) rules.push_back({.records = s});
    return rules;
}

/// How a pass emits.
struct emission_settings {
    std::uint64_t seed = 1;                     ///< keyed streams: the run's seed
    stream_pass pass = stream_pass::caustic;    ///< keyed streams: which pass
    std::uint64_t iteration = 0;                ///< keyed streams: SPPM's iteration (0: one-shot)
    stream_mode streams = stream_mode::keyed;   ///< sequential or keyed (automatic means keyed)
    unsigned threads = 1;                       ///< keyed: threads (0: every hardware thread)
    std::size_t batch = 0;                      ///< keyed: photons a batch (0: from the record rate)
    std::uint64_t give_up_after = 1'000'000;    ///< give up after this many with no record
    std::uint64_t max_emitted_per_record = 10'000; ///< give up after this many times the target
    std::function<void(const progress_report&)> progress{}; ///< called on the calling thread
    batch_sharing* sharing = nullptr; ///< keyed: processes sharing each batch (null: this one alone)
};

namespace detail {

/// The state of one light's emission: what was taken so far, the rule and the bounds. The one
/// place where the stop rule and the give-up bounds are written.
template <class Record>
class light_emission {
public:
    light_emission(const light& source, const stop_rule& rule, const emission_settings& s, pass_stats& stats,
                   std::vector<Record>& records)
        : source_(&source), rule_(rule), give_up_after_(s.give_up_after), stats_(&stats), records_(&records) {
        if (rule.records == stop_rule::unlimited && rule.photons == stop_rule::unlimited)
            throw std::invalid_argument("photon::emit_photons: a stop_rule needs a record or a photon limit");
        if (rule.records != stop_rule::unlimited) {
            const std::uint64_t target = std::max<std::uint64_t>(rule.records, 1);
            cap_ = s.max_emitted_per_record > stop_rule::unlimited / target ? stop_rule::unlimited
                                                                              : s.max_emitted_per_record * target;
        }
    }

    /// Photons taken (emitted) so far; the next index is this one.
    [[nodiscard]] std::uint64_t emitted() const noexcept { return emitted_; }
    [[nodiscard]] std::size_t taken() const noexcept { return count_only_ ? counted_ : records_->size(); }
    [[nodiscard]] const stop_rule& rule() const noexcept { return rule_; }

    /// True when the light must stop before emitting the next photon (with a note in the pass's
    /// stats when a give-up bound stops it).
    [[nodiscard]] bool done() const {
        if (taken() >= rule_.records || emitted_ >= rule_.photons) return true;
        if (!gave_up()) [[likely]]
            return false;
        stats_->gave_up = true;
        stats_->note = "light '" + source_->name + "' stored " + std::to_string(taken()) + " of " +
                       std::to_string(rule_.records) + " photons in " + std::to_string(emitted_) +
                       " emitted; emission stopped";
        return true;
    }

    /// How many more photons may be emitted before a photon limit or a give-up bound can stop the
    /// light (when `done()` is false: at least 1).
    [[nodiscard]] std::uint64_t room() const noexcept {
        std::uint64_t r = std::min(rule_.photons - emitted_, cap_ - emitted_);
        if (taken() == 0 && rule_.records != stop_rule::unlimited) r = std::min(r, give_up_after_ - emitted_);
        return r;
    }

    /// From now on only counts the records it takes and keeps none (a shared pass's process that
    /// does not receive the records: batch_sharing.hpp); `from` is then not read.
    void count_only() noexcept { count_only_ = true; }

    /// Takes one path that ended with `end` and whose records are [first, first + n) of `from`
    /// (none past the rule's record target).
    void take(path_end end, const std::vector<Record>& from, std::size_t first, std::size_t n) {
        ++emitted_;
        stats_->count(end);
        const std::size_t room = static_cast<std::size_t>(
            std::min<std::uint64_t>(n, rule_.records - std::min<std::uint64_t>(rule_.records, taken())));
        if (count_only_) {
            counted_ += room;
            return;
        }
        records_->insert(records_->end(), from.begin() + static_cast<std::ptrdiff_t>(first),
                         from.begin() + static_cast<std::ptrdiff_t>(first + room));
    }

    /// Takes n paths at once, with the path-end counts `ends` and the `records` records `from`,
    /// when taking them one by one could not stop the light inside them; returns false (nothing
    /// taken) otherwise.
    bool take_whole(std::uint64_t n, const pass_stats& ends, const std::vector<Record>& from, std::size_t records) {
        if (!(taken() + records < rule_.records && n <= room())) return false;
        emitted_ += n;
        stats_->add_ends(ends);
        if (count_only_) counted_ += records;
        else records_->insert(records_->end(), from.begin(), from.end());
        return true;
    }

    /// The sequential loop's take: the path appended its records to the light's own records.
    void take_appended(path_end end) {
        ++emitted_;
        stats_->count(end);
        if (taken() > rule_.records)
            records_->erase(records_->begin() + static_cast<std::ptrdiff_t>(rule_.records), records_->end());
    }

private:
    [[nodiscard]] bool gave_up() const noexcept {
        if (rule_.records == stop_rule::unlimited) return false;
        return (emitted_ >= give_up_after_ && taken() == 0) || emitted_ >= cap_;
    }

    const light* source_;
    stop_rule rule_;
    std::uint64_t give_up_after_;
    std::uint64_t cap_ = stop_rule::unlimited;
    std::uint64_t emitted_ = 0;
    bool count_only_ = false;
    std::size_t counted_ = 0;
    pass_stats* stats_;
    std::vector<Record>* records_;
};

} // namespace detail

/// Emits from every light: light k until `rules[k]` (or a give-up bound) stops it. For each emitted
/// photon p, `path(p, rng, out)` traces it (drawing from `rng`, appending its records to `out`) and
/// returns how it ended; after each light, `take(k, records, emitted)` receives the light's records
/// in index order and its photon count (e.g. to scale power by it). `stats` (kind and requested set
/// by the caller) gets the counts; `sequential` is the generator a sequential run draws from. In a
/// keyed run `path` is called from several threads at once.
template <class Record, uniform_random_source Rng, class Directions, flux_policy Flux, class Path, class Take>
void emit_photons(const std::vector<light>& lights, const std::vector<stop_rule>& rules,
                  const emission_settings& settings, const Directions& directions, const Flux& flux,
                  Rng& sequential, pass_stats& stats, const Path& path, Take&& take) {
    static_assert(direction_sampler<Directions, Rng>,
                  "photon::emit_photons: Directions must satisfy photon::direction_sampler");
    static_assert(requires(photon_t& p, Rng& rng, std::vector<Record>& out) {
        { path(p, rng, out) } -> std::same_as<path_end>;
    }, "photon::emit_photons: path(photon_t&, Rng&, std::vector<Record>&) must return a photon::path_end");
    std::vector<Record> records;
    const auto report = [&](const detail::light_emission<Record>& e) {
        if (settings.progress)
            settings.progress({stats.kind, stats.stored + e.taken(), stats.requested, stats.emitted + e.emitted()});
    };
    for (std::size_t k = 0; k < lights.size() && k < rules.size(); ++k) {
        const light& source = lights[k];
        records.clear();
        if (rules[k].records != stop_rule::unlimited)
            records.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(rules[k].records, 1u << 24)));
        detail::light_emission<Record> e(source, rules[k], settings, stats, records);
        bool keyed = false;
        if constexpr (keyed_random_source<Rng>) keyed = settings.streams != stream_mode::sequential;
        if (!keyed) {
            // The assignment's loop: one generator, photons in emission order.
            constexpr std::uint64_t report_every = 1u << 15;
            while (!e.done()) {
                photon_t p(source.location, directions.emit(sequential), flux.emitted_power(source));
                e.take_appended(path(p, sequential, records));
                if (e.emitted() % report_every == 0) report(e);
            }
        } else if constexpr (keyed_random_source<Rng>) {
            const unsigned threads = settings.threads == 0 ? hardware_threads() : settings.threads;
            // A shared pass sizes its batches from every process's threads (the same on all).
            const unsigned workers = settings.sharing == nullptr ? threads : settings.sharing->workers();
            constexpr std::size_t chunk = 512;                          // indices a thread takes at a time
            constexpr std::size_t largest_batch = std::size_t(1) << 18; // outcomes a batch at most
            using outcome = detail::path_outcome;
            if constexpr (!std::is_trivially_copyable_v<Record>) {
                if (settings.sharing != nullptr)
                    throw std::invalid_argument("photon::emit_photons: a shared pass needs trivially copyable records");
            }
            detail::share_buffers share;
            // Records a chunk, where this process keeps only its own chunks' records (else empty).
            std::vector<std::size_t> counts;
            if (settings.sharing != nullptr && settings.sharing->records_at_root_only() && settings.sharing->rank() != 0)
                e.count_only();
            // Each index's outcome; each chunk's records in index order (only those are kept: most
            // caustic photons are discarded) and its path-end counts.
            std::vector<outcome> ends;
            std::vector<std::vector<Record>> kept;
            std::vector<pass_stats> tallies;
            const stream_id first_id{settings.seed, static_cast<std::uint32_t>(k), settings.pass, settings.iteration, 0};
            while (!e.done()) {
                // How many to trace: what is still needed at the record rate seen so far, plus 5%.
                std::uint64_t size = settings.batch;
                if (size == 0) {
                    double wanted = double(e.rule().photons - e.emitted());
                    if (e.rule().records != stop_rule::unlimited) {
                        const double missing = double(e.rule().records - e.taken());
                        const double rate = e.emitted() > 0 && e.taken() > 0 ? double(e.taken()) / double(e.emitted()) : 0.0;
                        wanted = std::min(wanted, rate > 0.0 ? missing / rate * 1.05 + double(chunk)
                                                             : std::max(missing, 4096.0));
                    }
                    // At least a chunk a thread, at most largest_batch unless the threads need more.
                    const double least = double(chunk * workers);
                    size = static_cast<std::uint64_t>(std::clamp(wanted, least, std::max(least, double(largest_batch))));
                }
                size = std::min(size, e.room());
                ends.resize(static_cast<std::size_t>(size));
                const std::size_t chunks = (ends.size() + chunk - 1) / chunk;
                if (kept.size() < chunks) kept.resize(chunks);
                tallies.assign(chunks, pass_stats{});
                const std::uint64_t first = e.emitted();
                // Traces the chunk [begin, end) of the batch.
                const auto trace_chunk = [&](std::size_t begin, std::size_t end) {
                    // Fill a local vector (the chunk's old buffer, for its capacity) and hand it back
                    // at the end: neighbouring chunks' vector headers share cache lines, and writing
                    // them at every record from two threads would bounce those lines between cores.
                    std::vector<Record> mine;
                    mine.swap(kept[begin / chunk]);
                    mine.clear();
                    pass_stats tally;
                    stream_id id = first_id;
                    for (std::size_t j = begin; j < end; ++j) {
                        id.index = first + j;
                        Rng rng = Rng::keyed(id);
                        photon_t p(source.location, directions.emit(rng), flux.emitted_power(source));
                        const std::size_t before = mine.size();
                        const path_end how = path(p, rng, mine);
                        ends[j] = {static_cast<std::uint32_t>(mine.size() - before), how};
                        tally.count(how);
                    }
                    kept[begin / chunk].swap(mine);
                    tallies[begin / chunk] = tally;
                };
                if (settings.sharing == nullptr) {
                    parallel_for(ends.size(), threads, chunk, trace_chunk);
                } else if constexpr (std::is_trivially_copyable_v<Record>) {
                    detail::trace_shared<Record>(*settings.sharing, chunks, chunk, threads, trace_chunk, ends, kept, tallies,
                                         share, counts);
                }
                // Take the outcomes in index order, as the sequential loop would. A chunk that
                // cannot complete the rule nor cross a bound is taken whole; otherwise path by path.
                for (std::size_t c = 0; c < chunks && !e.done(); ++c) {
                    const std::size_t begin = c * chunk, end = std::min(ends.size(), begin + chunk);
                    if (e.take_whole(end - begin, tallies[c], kept[c], counts.empty() ? kept[c].size() : counts[c]))
                        continue;
                    detail::fill_outcomes(share, c, begin, end, ends, tallies[c]); // another process's chunk
                    std::size_t at = 0;
                    for (std::size_t j = begin; j < end && !e.done(); ++j) {
                        e.take(ends[j].end, kept[c], at, ends[j].records);
                        at += ends[j].records;
                    }
                }
                report(e);
            }
        }
        stats.emitted += e.emitted();
        stats.stored += e.taken(); // records.size(), or what a process that keeps none counted
        take(k, records, e.emitted());
    }
}

} // namespace photon
