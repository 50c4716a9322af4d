#pragma once
/// \file
/// The vocabulary of a photon pass: the two kinds of photon, how a path ends, which random streams
/// a pass used, what it counted (`pass_stats`) and how far it has got (`progress_report`).
/// Counts are per emitted photon (per path), whatever the path recorded: a path that deposited
/// three times and then escaped counts once, as escaped.
#include <cstddef>
#include <cstdint>
#include <string>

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
    absorbed,         ///< an event policy stopped it without storing it (e.g. after its deposits)
};

/// Where a photon's random numbers come from (see tracer.hpp's file comment).
enum class stream_mode : std::uint8_t {
    automatic,  ///< sequential for a single-sequence RNG on one thread, keyed otherwise
    sequential, ///< one generator seeded once, photons in emission order, one thread
    keyed,      ///< one stream per photon (random/keys.hpp's stream_id), any number of threads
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
    std::size_t stored = 0;    ///< records of this pass taken so far
    std::size_t requested = 0; ///< records this pass takes when done
    std::uint64_t emitted = 0; ///< photons of this pass emitted so far
};

/// Counts of one pass.
struct pass_stats {
    photon_kind kind = photon_kind::caustic;
    std::size_t requested = 0;
    std::size_t stored = 0; ///< records taken (for the spec passes: photons stored)
    std::uint64_t emitted = 0;
    std::uint64_t escaped = 0;
    std::uint64_t bounce_limit = 0;
    std::uint64_t opaque_first_hit = 0;
    std::uint64_t non_finite = 0;
    std::uint64_t absorbed = 0;
    bool skipped = false; ///< the pass did not run (see `note`)
    bool gave_up = false; ///< emission stopped before `requested` were stored (see `note`)
    stream_mode streams = stream_mode::sequential; ///< the random streams the pass used
    unsigned threads = 1;                          ///< the threads it ran on
    std::string note;     ///< why, in a sentence; empty when all went as asked

    /// Photons emitted whose path did not end by storing.
    [[nodiscard]] std::uint64_t discarded() const noexcept {
        return escaped + bounce_limit + opaque_first_hit + non_finite + absorbed;
    }
    /// Counts one path that ended with `end`.
    constexpr void count(path_end end) noexcept {
        switch (end) {
        case path_end::stored: break;
        case path_end::escaped: ++escaped; break;
        case path_end::bounce_limit: ++bounce_limit; break;
        case path_end::opaque_first_hit: ++opaque_first_hit; break;
        case path_end::non_finite: ++non_finite; break;
        case path_end::absorbed: ++absorbed; break;
        }
    }
    /// Adds the path-end counts of `other` (not its emitted or stored counts).
    constexpr void add_ends(const pass_stats& other) noexcept {
        escaped += other.escaped;
        bounce_limit += other.bounce_limit;
        opaque_first_hit += other.opaque_first_hit;
        non_finite += other.non_finite;
        absorbed += other.absorbed;
    }
};

} // namespace photon
