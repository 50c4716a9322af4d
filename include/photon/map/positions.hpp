#pragma once
/// \file
/// How a kd-tree reads the points of a storage it did not make (nanoflann's dataset adaptor, as a
/// concept the compiler checks). A `position_accessor` is any callable `position(i) -> dvec3` for
/// i in [0, n); `position_of` gives the position of the records photon knows (`deposit`,
/// `photon_t`, a bare `dvec3`), and `positions_of(storage)` turns any indexable storage of them
/// (`std::vector<deposit>`, `contiguous_storage`, `pointer_storage`, a `std::span`) into an
/// accessor. The tree reads each position once, while it is built.
#include <photon/core/deposit.hpp>
#include <photon/core/photon.hpp>
#include <photon/math/vec.hpp>

#include <concepts>
#include <cstddef>

namespace photon {

/// A callable giving the position of point i.
template <class P>
concept position_accessor = requires(const P& p, std::size_t i) {
    { p(i) } -> std::convertible_to<dvec3>;
};

/// A deposit's position.
[[nodiscard]] constexpr const dvec3& position_of(const deposit& d) noexcept { return d.position; }
/// A photon's position (where it stuck).
[[nodiscard]] constexpr const dvec3& position_of(const photon_t& p) noexcept { return p.position(); }
/// A bare point.
[[nodiscard]] constexpr const dvec3& position_of(const dvec3& p) noexcept { return p; }

/// A storage read by `size()` and `operator[]` whose elements have a `position_of`.
template <class S>
concept positioned_storage = requires(const S& s, std::size_t i) {
    { s.size() } -> std::convertible_to<std::size_t>;
    { position_of(s[i]) } -> std::convertible_to<dvec3>;
};

/// The accessor over a storage; the storage must outlive it (it holds a pointer).
template <positioned_storage S>
[[nodiscard]] auto positions_of(const S& storage) noexcept {
    return [s = &storage](std::size_t i) -> dvec3 { return position_of((*s)[i]); };
}

} // namespace photon
