#pragma once
/// \file
/// The `photon_storage` concept: where a tracer puts the photons that stick; read back with
/// `size()`, `operator[]` and range-for, yielding `const photon_t&`.
#include <photon/core/photon.hpp>

#include <concepts>
#include <cstddef>

namespace photon {

/// A photon storage policy.
template <class S>
concept photon_storage = std::default_initializable<S> && std::copyable<S> &&
                         requires(S& s, const S& cs, const photon_t& p, std::size_t i) {
                             s.push_back(p);
                             s.reserve(i);
                             s.clear();
                             { cs.size() } -> std::same_as<std::size_t>;
                             { cs[i] } -> std::same_as<const photon_t&>;
                             { *cs.begin() } -> std::same_as<const photon_t&>;
                             cs.end();
                         };

} // namespace photon
