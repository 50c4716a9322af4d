#pragma once
/// \file
/// The shared side of `emit_photons`' keyed batch (emission.hpp, batch_sharing.hpp): this
/// process traces its chunks (claimed as it comes free, or its range of the speed split), sends
/// their list, outcomes and records as bytes, and fills in every other process's chunks from what
/// they sent. Wire format of one process's part of a batch: 8 bytes of its busy seconds (a
/// double: the next batch's split, `split_batch`), 8 bytes of its chunk count K (a uint64), then
/// K blocks, one a chunk in increasing chunk order: the chunk's index (a uint32) and 4 zero bytes,
/// its summary of 32 bytes (its record count, a uint64, then its paths that ended escaped, at the
/// bounce limit, opaque at the first hit, non-finite and absorbed, a uint32 each, and 4 zero
/// bytes), its photons' outcomes in index order, 4 bytes each (records << 3 | path_end), and its
/// records, as the records' bytes (when the records stay at the root they go, chunk after chunk,
/// in a message of their own); integers in the machine's byte order. A block is written as soon
/// as its chunk is traced, while its records are still in cache. A chunk that the take loop takes
/// whole needs only its summary; the outcomes of another process's chunk are read only when the
/// take goes into it path by path (`fill_outcomes`: at most a few chunks a light).
/// Every process receives the same bytes, so every process that finds them malformed throws alike
/// (records kept at the root: their message reaches process 0 alone, which throws alone and tells
/// the others at their next collective, as a failed program does).
/// The processes must run the same build on machines of one byte order (as mpirun runs them).
#include <photon/core/parallel.hpp>
#include <photon/trace/batch_sharing.hpp>
#include <photon/trace/pass_stats.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace photon::detail {

/// One path's outcome in a keyed batch: how many records it appended and how it ended.
struct path_outcome {
    std::uint32_t records;
    path_end end;
};

/// What a shared pass keeps between batches: its send and receive buffers, and how fast each
/// process went in the last batch (chunks traced, seconds busy), which every process received
/// alike and from which every process computes the same shares of the next batch.
struct share_buffers {
    std::vector<std::byte> mine, all, records;
    std::vector<std::size_t> sizes;
    std::vector<double> busy;         ///< process r's seconds between its last two collectives
    std::vector<std::size_t> traced;  ///< chunks process r traced in those seconds
    std::vector<std::size_t> bounds;  ///< the speed split: process r traces chunks [bounds[r], bounds[r + 1])
    std::vector<std::uint32_t> claimed;            ///< this process's chunks of the batch, increasing
    std::vector<std::vector<std::uint32_t>> lists; ///< process r's chunks of the batch, as it sent them
    std::vector<std::uint32_t> owner;              ///< who traced each chunk of the batch
    std::vector<std::size_t> outcomes_at;          ///< where chunk c's outcomes are in `all` (npos: in `ends`)
    std::vector<std::size_t> records_of;           ///< chunk c's record count, as its summary gave it
    std::vector<std::byte> gathered;               ///< the records gathered at process 0 (`all` keeps the outcomes)
    std::chrono::steady_clock::time_point since = std::chrono::steady_clock::now(); ///< the last collective's end
};

/// A chunk's summary on the wire, and the block head it is part of (see the file comment).
inline constexpr std::size_t summary_bytes = 32;
inline constexpr std::size_t block_head_bytes = 8 + summary_bytes;

/// Writes a chunk's summary: its record count and path-end counts.
inline void write_summary(std::byte* at, std::uint64_t records, const pass_stats& t) {
    const std::uint32_t ends[6] = {static_cast<std::uint32_t>(t.escaped), static_cast<std::uint32_t>(t.bounce_limit),
                                   static_cast<std::uint32_t>(t.opaque_first_hit), static_cast<std::uint32_t>(t.non_finite),
                                   static_cast<std::uint32_t>(t.absorbed), 0};
    std::memcpy(at, &records, 8);
    std::memcpy(at + 8, ends, sizeof ends);
}

/// Reads the summary of a chunk of `paths` paths into `t` (its path-end counts) and returns its
/// record count; throws when the counts cannot be a chunk's of `paths` paths.
inline std::uint64_t read_summary(const std::byte* at, std::size_t paths, pass_stats& t) {
    std::uint64_t records = 0;
    std::uint32_t ends[6] = {};
    std::memcpy(&records, at, 8);
    std::memcpy(ends, at + 8, sizeof ends);
    const std::uint64_t ended = std::uint64_t(ends[0]) + ends[1] + ends[2] + ends[3] + ends[4];
    if (ended > paths || ends[5] != 0 || records >= (std::uint64_t(paths) << 29))
        throw std::runtime_error("photon::emit_photons: a process sent a bad chunk summary");
    t = pass_stats{};
    t.escaped = ends[0];
    t.bounce_limit = ends[1];
    t.opaque_first_hit = ends[2];
    t.non_finite = ends[3];
    t.absorbed = ends[4];
    return records;
}

/// Fills `ends` over chunk c of the batch (indices [begin, end)) from the outcomes another
/// process sent, unless they are already there (this process's chunk, or read before); throws
/// when they are malformed or do not add up to the chunk's summary. The take loop calls it before
/// it takes chunk c path by path; every process reads the same bytes for the same chunks, so all
/// refuse alike.
inline void fill_outcomes(share_buffers& b, std::size_t c, std::size_t begin, std::size_t end,
                          std::vector<path_outcome>& ends, const pass_stats& summary) {
    constexpr std::size_t npos = static_cast<std::size_t>(-1);
    if (c >= b.outcomes_at.size() || b.outcomes_at[c] == npos) return;
    const std::byte* from = b.all.data() + b.outcomes_at[c];
    std::uint64_t records = 0;
    pass_stats tally;
    for (std::size_t j = begin; j < end; ++j, from += 4) {
        std::uint32_t packed = 0;
        std::memcpy(&packed, from, 4);
        if ((packed & 7u) > static_cast<std::uint32_t>(path_end::absorbed))
            throw std::runtime_error("photon::emit_photons: a process sent a bad path end");
        ends[j] = {packed >> 3, static_cast<path_end>(packed & 7u)};
        records += packed >> 3;
        tally.count(ends[j].end);
    }
    if (records != b.records_of[c] || tally.escaped != summary.escaped || tally.bounce_limit != summary.bounce_limit ||
        tally.opaque_first_hit != summary.opaque_first_hit || tally.non_finite != summary.non_finite ||
        tally.absorbed != summary.absorbed)
        throw std::runtime_error("photon::emit_photons: a process sent outcomes that disagree with its chunk's summary");
    b.outcomes_at[c] = npos;
}

/// Process r's chunks of a batch of `chunks` (bounds[r] to bounds[r + 1]): the even split of
/// `share_begin` for the first batch; then in proportion to each process's speed in the last
/// batch (chunks a busy second, its tracing and its serial work together: the records it copied,
/// the take loop), so that a process with more work between batches, or a slower core, gets
/// fewer chunks and nobody waits long in the collective. Every process computes it from the same
/// received numbers, so all agree; the split changes nothing but speed (index order is kept).
inline void split_batch(std::size_t chunks, unsigned ranks, share_buffers& b) {
    b.bounds = speed_split(chunks, ranks, b.traced, b.busy);
}

/// A shared batch: traces this process's chunks on `threads` threads with `trace_chunk` (the
/// chunks it claims as it comes free when the sharing `hands_out_chunks()`; otherwise its range of
/// the speed split), sends their list, their outcomes (each packed in 4 bytes: records << 3 | end)
/// and records, and fills `ends`, `kept` and `tallies` of every other process's chunks from what
/// they sent, so that all of the batch is known on every process. When the sharing keeps the
/// records at process 0 (`records_at_root_only`), the list and outcomes go to every process and
/// the records to process 0 alone: process 0 sends no records (it has its own), and on the other
/// processes `counts[c]` is chunk c's record count while `kept` holds only their own chunks'
/// records (`counts` is left empty wherever `kept` is complete).
/// (`trace_chunk` is type-erased: one instantiation a record type, not one a path function; with
/// it a template, every emit_photons instantiation compiled its own copy: test_check's main file
/// took 92 s under ASan instead of 60.)
template <class Record>
void trace_shared(batch_sharing& sharing, std::size_t chunks, std::size_t chunk, unsigned threads,
                  const std::function<void(std::size_t, std::size_t)>& trace_chunk, std::vector<path_outcome>& ends,
                  std::vector<std::vector<Record>>& kept, std::vector<pass_stats>& tallies, share_buffers& buffers,
                  std::vector<std::size_t>& counts) {
    static_assert(std::is_trivially_copyable_v<Record>, "photon::emit_photons: shared records must be trivially copyable");
    const unsigned ranks = sharing.ranks(), rank = sharing.rank();
    const bool at_root = sharing.records_at_root_only();
    const auto index_of = [&](std::size_t c) { return std::min(ends.size(), c * chunk); };
    std::vector<std::uint32_t>& claimed = buffers.claimed;
    std::string failure;
    claimed.clear();
    buffers.mine.clear();
    buffers.records.clear();
    counts.clear();
    const bool send_records = !at_root || rank != 0;
    // This process's part (see the file comment): its header, then a block a chunk, appended as
    // soon as the chunk is traced (its records are still in cache), records to a message of their
    // own when they stay at the root.
    const auto append_block = [&](std::uint32_t c) {
        const std::size_t b = index_of(c), e = index_of(std::size_t(c) + 1);
        std::vector<std::byte>& m = buffers.mine;
        const std::size_t at0 = m.size();
        m.resize(at0 + block_head_bytes + 4 * (e - b));
        std::byte* at = m.data() + at0;
        const std::uint32_t head[2] = {c, 0};
        std::memcpy(at, head, 8);
        write_summary(at + 8, kept[c].size(), tallies[c]);
        at += block_head_bytes;
        for (std::size_t j = b; j < e; ++j, at += 4) {
            if (ends[j].records >= (1u << 29))
                throw std::length_error("photon::emit_photons: a path appended more than 2^29 records");
            const std::uint32_t packed = (ends[j].records << 3) | static_cast<std::uint32_t>(ends[j].end);
            std::memcpy(at, &packed, 4);
        }
        if (!send_records || kept[c].empty()) return;
        const auto* bytes = reinterpret_cast<const std::byte*>(kept[c].data());
        std::vector<std::byte>& to = at_root ? buffers.records : m;
        to.insert(to.end(), bytes, bytes + kept[c].size() * sizeof(Record));
    };
    try {
        if (chunks >= (std::size_t(1) << 32))
            throw std::length_error("photon::emit_photons: a shared batch has more than 2^32 chunks");
        buffers.mine.resize(16);
        if (sharing.hands_out_chunks()) {
            // In waves: one chunk at a time on one thread; otherwise two a thread, traced at once.
            const std::size_t wave = threads <= 1 ? 1 : 2 * std::size_t(threads);
            for (bool open = true; open;) {
                const std::size_t first = claimed.size();
                while (claimed.size() - first < wave) {
                    const std::size_t c = sharing.claim_chunk(chunks);
                    if (c == chunks) {
                        open = false;
                        break;
                    }
                    claimed.push_back(static_cast<std::uint32_t>(c));
                }
                parallel_for(claimed.size() - first, threads, 1, [&](std::size_t b, std::size_t e) {
                    for (std::size_t i = first + b; i < first + e; ++i)
                        trace_chunk(index_of(claimed[i]), index_of(std::size_t(claimed[i]) + 1));
                });
                for (std::size_t i = first; i < claimed.size(); ++i) append_block(claimed[i]);
            }
        } else {
            split_batch(chunks, ranks, buffers);
            const std::size_t c0 = buffers.bounds[rank], c1 = buffers.bounds[rank + 1];
            for (std::size_t c = c0; c < c1; ++c) claimed.push_back(static_cast<std::uint32_t>(c));
            const std::size_t base = index_of(c0);
            parallel_for(index_of(c1) - base, threads, chunk,
                         [&](std::size_t b, std::size_t e) { trace_chunk(base + b, base + e); });
            for (const std::uint32_t c : claimed) append_block(c);
        }
        // The header: busy seconds since the last collective (for the split) and the chunk count.
        const double busy = std::chrono::duration<double>(std::chrono::steady_clock::now() - buffers.since).count();
        const std::uint64_t listed = claimed.size();
        std::memcpy(buffers.mine.data(), &busy, 8);
        std::memcpy(buffers.mine.data() + 8, &listed, 8);
    } catch (const std::exception& e) {
        failure = e.what();
        if (failure.empty()) failure = "unknown failure";
    } catch (...) {
        failure = "unknown failure";
    }
    // A failure is told to every process here, and every process (this one too) leaves by the
    // same sharing_failure: none may go on to another collective the others will not reach.
    sharing.all_gather(buffers.mine, failure, buffers.all, buffers.sizes);
    if (!failure.empty()) throw sharing_failure(rank, failure); // for a sharing that did not throw
    buffers.since = std::chrono::steady_clock::now();
    buffers.busy.assign(ranks, 0.0);
    buffers.traced.assign(ranks, 0);
    buffers.lists.resize(ranks);
    // Who traced each chunk (`ranks`: nobody yet). Every process reads the same bytes, so every
    // process refuses a malformed batch alike.
    constexpr std::size_t npos = static_cast<std::size_t>(-1);
    std::vector<std::uint32_t>& owner = buffers.owner;
    owner.assign(chunks, ranks);
    buffers.outcomes_at.assign(chunks, npos);
    buffers.records_of.assign(chunks, 0);
    if (at_root) counts.assign(chunks, 0);
    const std::byte* const all = buffers.all.data();
    const std::byte* from = all;
    for (unsigned r = 0; r < ranks; ++r) {
        const std::byte* end_of_rank = from + buffers.sizes[r];
        const auto left = [&] { return std::size_t(end_of_rank - from); };
        std::uint64_t listed = 0;
        if (buffers.sizes[r] < 16) throw std::runtime_error("photon::emit_photons: a process sent too few bytes");
        std::memcpy(&buffers.busy[r], from, 8);
        std::memcpy(&listed, from + 8, 8);
        from += 16;
        if (listed > chunks || left() / block_head_bytes < listed)
            throw std::runtime_error("photon::emit_photons: a process sent too few bytes");
        std::vector<std::uint32_t>& list = buffers.lists[r];
        list.clear();
        buffers.traced[r] = static_cast<std::size_t>(listed);
        // Its blocks: each chunk's index, summary and outcomes (the outcomes stay where they are
        // until the take loop needs them: fill_outcomes), and its records when they come along.
        for (std::uint64_t i = 0; i < listed; ++i) {
            std::uint32_t head[2] = {};
            if (left() < block_head_bytes) throw std::runtime_error("photon::emit_photons: a process sent too few bytes");
            std::memcpy(head, from, 8);
            const std::uint32_t c = head[0];
            if (c >= chunks || head[1] != 0 || (!list.empty() && c <= list.back()))
                throw std::runtime_error("photon::emit_photons: a process listed its chunks out of order");
            if (owner[c] != ranks)
                throw std::runtime_error("photon::emit_photons: chunk " + std::to_string(c) + " of a batch was traced by processes " +
                                         std::to_string(owner[c]) + " and " + std::to_string(r));
            owner[c] = r;
            list.push_back(c);
            const std::size_t paths = index_of(std::size_t(c) + 1) - index_of(c);
            pass_stats summary;
            const std::uint64_t records = read_summary(from + 8, paths, summary);
            from += block_head_bytes;
            if (left() / 4 < paths) throw std::runtime_error("photon::emit_photons: a process sent too few bytes");
            const std::size_t outcomes_at = std::size_t(from - all);
            from += 4 * paths;
            if (r == rank) { // its own chunk: what it sent is what it has
                if (!counts.empty()) counts[c] = kept[c].size();
                if (records != kept[c].size() || (!at_root && left() / sizeof(Record) < records))
                    throw std::runtime_error("photon::emit_photons: this process's own part came back changed");
                if (!at_root) from += kept[c].size() * sizeof(Record);
                continue;
            }
            tallies[c] = summary;
            buffers.records_of[c] = static_cast<std::size_t>(records);
            buffers.outcomes_at[c] = outcomes_at;
            if (at_root) {
                counts[c] = buffers.records_of[c]; // process 0: read by the records' message below, then cleared
                continue;
            }
            if (left() / sizeof(Record) < records)
                throw std::runtime_error("photon::emit_photons: a process sent too few record bytes");
            kept[c].resize(buffers.records_of[c]);
            if (records > 0) std::memcpy(kept[c].data(), from, kept[c].size() * sizeof(Record));
            from += kept[c].size() * sizeof(Record);
        }
        if (from != end_of_rank) throw std::runtime_error("photon::emit_photons: a process sent extra bytes");
    }
    for (std::size_t c = 0; c < chunks; ++c)
        if (owner[c] == ranks)
            throw std::runtime_error("photon::emit_photons: chunk " + std::to_string(c) + " of a batch was traced by no process");
    if (!at_root) return;
    // The records, to process 0 alone (every process got the same outcomes, so all are here), in
    // their own buffer: `all` keeps the outcomes for fill_outcomes.
    sharing.gather_to_root(buffers.records, buffers.gathered, buffers.sizes);
    buffers.since = std::chrono::steady_clock::now(); // the wait for the root is not busy time
    if (rank != 0) return;
    // (kept is sized only now, not before the gather: the others need not wait for it.)
    from = buffers.gathered.data();
    for (unsigned r = 1; r < ranks; ++r) {
        const std::byte* end_of_rank = from + buffers.sizes[r];
        for (const std::uint32_t c : buffers.lists[r]) {
            const std::size_t bytes = counts[c] * sizeof(Record);
            if (std::size_t(end_of_rank - from) < bytes)
                throw std::runtime_error("photon::emit_photons: a process sent too few record bytes");
            kept[c].resize(counts[c]);
            if (bytes > 0) std::memcpy(kept[c].data(), from, bytes);
            from += bytes;
        }
        if (from != end_of_rank) throw std::runtime_error("photon::emit_photons: a process sent extra bytes");
    }
    counts.clear(); // kept is complete here
}

} // namespace photon::detail
