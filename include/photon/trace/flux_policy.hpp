#pragma once
/// \file
/// The `flux_policy` concept: how many photons each light emits (`shares`) and what power a
/// photon carries: at emission, after a diffuse or specular bounce, and once its light's
/// emission count is known (`finish`).
#include <photon/math/vec.hpp>
#include <photon/scene/material.hpp>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace photon {

/// A flux policy.
template <class F>
concept flux_policy = requires(const F& f, const std::vector<light>& lights, std::size_t n,
                               const light& l, const material& m, const dvec3& power,
                               std::uint64_t emitted) {
    { f.shares(lights, n) } -> std::same_as<std::vector<std::size_t>>;
    { f.emitted_power(l) } -> std::same_as<dvec3>;
    { f.after_diffuse(power, m) } -> std::same_as<dvec3>;
    { f.after_specular(power, m) } -> std::same_as<dvec3>;
    { f.finish(power, emitted) } -> std::same_as<dvec3>;
};

} // namespace photon
