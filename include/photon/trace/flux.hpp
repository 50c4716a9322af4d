#pragma once
/// \file
/// Flux policies: how many photons each light emits and what power a photon carries.
/// - `spec_flux`: N shared equally among the lights; every photon has power (100, 100, 100)
///   whatever N is and whatever it bounced off;
/// - `physical_flux`: N shared in proportion to each light's power (the sum of its emissivity);
///   a photon carries light power / photons emitted by that light, times surface colour over
///   survival probability at each bounce (so the roulette stays unbiased).
#include <photon/core/photon.hpp>
#include <photon/math/vec.hpp>
#include <photon/scene/material.hpp>
#include <photon/trace/flux_policy.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace photon {

/// n split into `weights.size()` parts in proportion to the weights, by largest remainder (the
/// parts add up to n; equal weights give n / L each, the first n % L one more).
[[nodiscard]] inline std::vector<std::size_t> proportional_shares(const std::vector<double>& weights,
                                                                  std::size_t n) {
    std::vector<std::size_t> out(weights.size(), 0);
    if (weights.empty()) return out;
    const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
    if (!(total > 0.0)) return proportional_shares(std::vector<double>(weights.size(), 1.0), n);
    std::vector<std::pair<double, std::size_t>> remainders;
    std::size_t given = 0;
    for (std::size_t k = 0; k < weights.size(); ++k) {
        const double exact = static_cast<double>(n) * std::max(0.0, weights[k]) / total;
        out[k] = static_cast<std::size_t>(exact);
        given += out[k];
        remainders.emplace_back(-(exact - static_cast<double>(out[k])), k);
    }
    std::stable_sort(remainders.begin(), remainders.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 0; given < n; ++k, ++given) ++out[remainders[k % remainders.size()].second];
    return out;
}

/// The spec's flux: equal shares, constant power.
struct spec_flux {
    double power = basic_photon<double>::spec_power;

    [[nodiscard]] std::vector<std::size_t> shares(const std::vector<light>& lights, std::size_t n) const {
        return proportional_shares(std::vector<double>(lights.size(), 1.0), n);
    }
    [[nodiscard]] dvec3 emitted_power(const light&) const noexcept { return dvec3(power); }
    [[nodiscard]] dvec3 after_diffuse(const dvec3& p, const material&) const noexcept { return p; }
    [[nodiscard]] dvec3 after_specular(const dvec3& p, const material&) const noexcept { return p; }
    [[nodiscard]] dvec3 finish(const dvec3& p, std::uint64_t) const noexcept { return p; }
};

/// Physically based flux: shares by power, power = light power / emitted, weighted at bounces.
struct physical_flux {
    [[nodiscard]] std::vector<std::size_t> shares(const std::vector<light>& lights, std::size_t n) const {
        std::vector<double> weights;
        for (const auto& l : lights) weights.push_back(l.emissivity.x + l.emissivity.y + l.emissivity.z);
        return proportional_shares(weights, n);
    }
    [[nodiscard]] dvec3 emitted_power(const light& l) const noexcept { return l.emissivity; }
    // Survival probability of a diffuse bounce is Kd = mean(diffuse): colour / Kd keeps the
    // expected power right (Jensen, "Realistic image synthesis using photon mapping", 2.4).
    [[nodiscard]] dvec3 after_diffuse(const dvec3& p, const material& m) const noexcept {
        return p * m.diffuse / m.kd();
    }
    [[nodiscard]] dvec3 after_specular(const dvec3& p, const material& m) const noexcept {
        return p * m.specular / m.ks();
    }
    [[nodiscard]] dvec3 finish(const dvec3& p, std::uint64_t emitted) const noexcept {
        return emitted > 0 ? p / static_cast<double>(emitted) : p;
    }
};

static_assert(flux_policy<spec_flux>);
static_assert(flux_policy<physical_flux>);

} // namespace photon
