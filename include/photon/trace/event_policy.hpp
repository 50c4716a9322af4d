#pragma once
/// \file
/// The `event_policy` concept: what a path does at each hit. The walk (walk.hpp) finds the hit and
/// hands it over as a `path_event` (path_event.hpp: the hit, its material, the arriving photon, the
/// bounce number and path flags); the policy answers with an `event_step`:
/// - scatter: a new direction and power, and the path goes on (after recording into `out`, if it
///   deposits: Jensen's "deposit at every diffuse event and go on");
/// - stop: the path ends with a `path_end` reason (after recording, if it sticks: the spec's rule).
/// A side effect in place of a record (SPPM's splat into the visible points near the hit) is the
/// policy's own business; it records nothing. This is how nanoflann's `findNeighbors` walks its
/// tree and hands each candidate to a result set (`addPoint`) that decides what to keep.
///
/// `at_event` is const and may run on several threads at once (one photon each): a policy keeps
/// no per-path state (the path's state is in the event), and a shared side effect must be safe
/// to make from several threads. Random numbers come from `rng` only: the photon's own stream.
#include <photon/trace/path_event.hpp>

#include <concepts>

namespace photon {

/// An event policy over hits of type Hit, drawing from Rng, recording into Sink.
template <class P, class Hit, class Rng, class Sink>
concept event_policy = requires(const P& p, const path_event<Hit>& e, Rng& rng, Sink& out) {
    { p.at_event(e, rng, out) } -> std::same_as<event_step>;
};

} // namespace photon
