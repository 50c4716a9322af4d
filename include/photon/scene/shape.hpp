#pragma once
/// \file
/// The `shape` concept: what a primitive kind of a `scene<...>` must answer, and
/// `split_hit_shape`, the shapes whose hit is built in two steps (t first).
#include <photon/math/ray.hpp>
#include <photon/scene/hit.hpp>

#include <concepts>
#include <optional>

namespace photon {

/// A shape: `s.intersect(ray, t_min, t_max)` returns the nearest hit with t_min < t < t_max.
template <class S>
concept shape = requires(const S& s, const basic_ray<typename S::scalar>& r, typename S::scalar t) {
    typename S::scalar;
    { s.intersect(r, t, t) } -> std::same_as<std::optional<surface_hit<typename S::scalar>>>;
};

/// A shape whose hit splits in two: `s.hit_distance(ray, t_min, t_max)` gives the nearest t alone,
/// `s.hit_at(ray, t)` the hit at that t (equal to what `intersect` returns). A scene's closest-hit
/// loop then builds one hit a ray, for the winner, instead of one for every closer candidate.
template <class S>
concept split_hit_shape = shape<S> && requires(const S& s, const basic_ray<typename S::scalar>& r,
                                               typename S::scalar t) {
    { s.hit_distance(r, t, t) } -> std::same_as<std::optional<typename S::scalar>>;
    { s.hit_at(r, t) } -> std::same_as<surface_hit<typename S::scalar>>;
};

} // namespace photon
