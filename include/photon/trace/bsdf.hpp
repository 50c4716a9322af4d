#pragma once
/// \file
/// `course_bsdf`: the course material as one BSDF (rendering-notes, "Materials as a BSDF"), the
/// model of `bsdf_policy` that photons and camera paths share. Conventions (bsdf_policy.hpp):
/// - `wo`, `wi` unit and pointing away from the surface; `n` the shape's unit geometric normal,
///   unflipped; the side `n` points into is the outside, of index `n_outside` (1 unless set), the
///   other side the material's inside, of index `ior`. eta_i is the index on the side of `wo`,
///   eta_t the other;
/// - the BSDF is (1 - alpha) O + alpha D: O = Lambert with albedo rho_d (the material's `diffuse`)
///   plus a perfect mirror of reflectance rho_s (`specular`); D a smooth dielectric: Fresnel
///   reflection (unpolarised, exact), refraction by Snell's law, total internal reflection where
///   Snell's law has no solution. `ambient` is ignored;
/// - two-sided: the diffuse lobe scatters on the side of `wo` (the normal flipped toward it), the
///   mirror reflects on either side, the dielectric enters from the outside and leaves from the
///   inside;
/// - a lobe is picked with probability proportional to its weight's mean: w_d = (1 - alpha)
///   mean(rho_d), w_s = (1 - alpha) mean(rho_s), w_t = alpha; the rest, 1 - (w_d + w_s + w_t), is
///   absorption (Russian roulette). When the weights add up to more than 1 (rho_d + rho_s > 1: not
///   energy-conserving, see `energy_warnings`) they are scaled to add up to 1. Inside D, reflection
///   is picked with probability F. Each sample's weight is its lobe's colour over its probability,
///   so the expected weight is the albedo and the estimate stays unbiased.
#include <photon/math/optics.hpp>
#include <photon/math/vec.hpp>
#include <photon/random/directions.hpp>
#include <photon/scene/material.hpp>
#include <photon/trace/bsdf_policy.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace photon {

/// The probabilities of the course BSDF's lobes (independent of direction; the dielectric splits
/// its share into reflection F and transmission 1 - F at the event).
struct lobe_probabilities {
    double diffuse = 0.0;    ///< P(Lambert lobe)
    double mirror = 0.0;     ///< P(mirror lobe)
    double dielectric = 0.0; ///< P(dielectric): reflection F, refraction 1 - F of it

    /// The probability of absorption: what the lobes leave.
    [[nodiscard]] double absorbed() const noexcept {
        return std::max(0.0, 1.0 - (diffuse + mirror + dielectric));
    }
};

/// The course material as a BSDF (see the file comment).
struct course_bsdf {
    double n_outside = 1.0; ///< index of the side the normal points into

    /// The lobe probabilities of material m: each lobe's weight's mean, scaled down to a sum of 1
    /// when they exceed it. Negative colour components count as 0.
    [[nodiscard]] static lobe_probabilities probabilities(const material& m) noexcept {
        const double alpha = std::clamp(m.alpha, 0.0, 1.0);
        lobe_probabilities p{(1.0 - alpha) * std::max(0.0, mean(glm::max(m.diffuse, dvec3(0.0)))),
                             (1.0 - alpha) * std::max(0.0, mean(glm::max(m.specular, dvec3(0.0)))),
                             alpha};
        const double total = p.diffuse + p.mirror + p.dielectric;
        if (total > 1.0) {
            // Scaled to a sum of 1; the last lobe present takes what rounding leaves, so that no
            // uniform below 1 is absorbed.
            p = {p.diffuse / total, p.mirror / total, p.dielectric / total};
            if (p.dielectric > 0.0) p.dielectric = 1.0 - p.diffuse - p.mirror;
            else if (p.mirror > 0.0) p.mirror = 1.0 - p.diffuse;
            else p.diffuse = 1.0;
        }
        return p;
    }

    /// True when the material has a diffuse lobe (a photon arriving there is deposited).
    [[nodiscard]] bool has_diffuse(const material& m) const noexcept { return probabilities(m).diffuse > 0.0; }

    /// The diffuse part's f: (1 - alpha) rho_d / pi when wo and wi are on the same side, else 0.
    [[nodiscard]] dvec3 f(const material& m, const dvec3& wo, const dvec3& wi, const dvec3& n) const noexcept {
        if (!same_side(wo, wi, n)) return dvec3(0.0);
        return (1.0 - std::clamp(m.alpha, 0.0, 1.0)) * glm::max(m.diffuse, dvec3(0.0)) * std::numbers::inv_pi;
    }

    /// The density of sampling wi from wo by the diffuse lobe: P(diffuse) |cos theta_i| / pi.
    [[nodiscard]] double pdf(const material& m, const dvec3& wo, const dvec3& wi, const dvec3& n) const noexcept {
        if (!same_side(wo, wi, n)) return 0.0;
        return probabilities(m).diffuse * std::fabs(glm::dot(wi, n)) * std::numbers::inv_pi;
    }

    /// Samples a scattering event from wo; `std::nullopt` when the path is absorbed.
    [[nodiscard]] std::optional<bsdf_sample> sample(const material& m, const dvec3& wo, const dvec3& n,
                                                    double u_lobe, glm::dvec2 u_dir,
                                                    transport_mode mode) const noexcept {
        const lobe_probabilities p = probabilities(m);
        const double alpha = std::clamp(m.alpha, 0.0, 1.0);
        const double cos_o = glm::dot(wo, n);
        // The normal on the side of wo (grazing wo, cos_o = 0, counts as the outside).
        const dvec3 n_wo = cos_o >= 0.0 ? n : -n;
        if (u_lobe < p.diffuse) {
            bsdf_sample s;
            s.wi = cosine_direction(u_dir, n_wo);
            s.lobe = bsdf_lobe::diffuse;
            // f cos / pdf = ((1 - alpha) rho_d / pi) cos / (P_d cos / pi).
            s.weight = (1.0 - alpha) * glm::max(m.diffuse, dvec3(0.0)) / p.diffuse;
            s.pdf = p.diffuse * std::fabs(glm::dot(s.wi, n)) * std::numbers::inv_pi;
            return s;
        }
        u_lobe -= p.diffuse;
        if (u_lobe < p.mirror) {
            bsdf_sample s;
            s.wi = reflect(-wo, n);
            s.lobe = bsdf_lobe::mirror;
            s.weight = (1.0 - alpha) * glm::max(m.specular, dvec3(0.0)) / p.mirror;
            s.pdf = p.mirror;
            return s;
        }
        u_lobe -= p.mirror;
        if (!(u_lobe < p.dielectric)) return std::nullopt; // absorbed
        // The dielectric: entering when wo is outside. eta = eta_i / eta_t.
        const bool entering = cos_o >= 0.0;
        const double eta = entering ? n_outside / m.ior : m.ior / n_outside;
        const double fresnel = fresnel_dielectric(std::fabs(cos_o), eta);
        // Reuse u_lobe, rescaled to [0, 1) inside the dielectric's share, for reflect-or-refract.
        const double u_fresnel = u_lobe / p.dielectric;
        bsdf_sample s;
        if (u_fresnel >= fresnel) {
            if (const std::optional<dvec3> t = refract_snell(-wo, n_wo, eta)) {
                s.wi = *t;
                s.lobe = bsdf_lobe::transmission;
                s.pdf = p.dielectric * (1.0 - fresnel);
                // alpha (1 - F) / (P_t (1 - F)); radiance also by (eta_i / eta_t)^2 (pbrt-v4 11.3).
                const double scale = mode == transport_mode::radiance ? eta * eta : 1.0;
                s.weight = dvec3(alpha / p.dielectric * scale);
                return s;
            }
            // Rounding put F just below 1 at the critical angle: Snell has no solution; reflect.
        }
        s.wi = reflect(-wo, n);
        s.lobe = bsdf_lobe::reflection;
        s.pdf = p.dielectric * fresnel;
        s.weight = dvec3(alpha / p.dielectric);
        return s;
    }

    /// A cosine-weighted direction about the unit normal n from two uniforms (Malley's method: a
    /// uniform point on the unit disk, r = sqrt(u.x), phi = 2 pi u.y, lifted to the hemisphere).
    [[nodiscard]] static dvec3 cosine_direction(glm::dvec2 u, const dvec3& n) noexcept {
        const double r = std::sqrt(u.x);
        const double phi = 2.0 * std::numbers::pi * u.y;
        const double x = r * std::cos(phi), y = r * std::sin(phi);
        const double z = std::sqrt(std::max(0.0, 1.0 - x * x - y * y));
        return glm::normalize(frame::around(n).to_world({x, y, z}));
    }

private:
    [[nodiscard]] static bool same_side(const dvec3& wo, const dvec3& wi, const dvec3& n) noexcept {
        return glm::dot(wo, n) * glm::dot(wi, n) > 0.0;
    }
};

static_assert(bsdf_policy<course_bsdf>, "photon::course_bsdf must satisfy photon::bsdf_policy");

/// Warnings for materials that are not energy-conserving: rho_d + rho_s > 1 in a channel
/// (rendering-notes: warn, do not reject). One line a material, naming it and the channels.
[[nodiscard]] inline std::vector<std::string> energy_warnings(const std::vector<material>& materials) {
    std::vector<std::string> out;
    constexpr const char* channel[] = {"red", "green", "blue"};
    for (const material& m : materials) {
        const dvec3 sum = m.diffuse + m.specular;
        std::string over;
        for (int c = 0; c < 3; ++c) {
            if (!(sum[c] > 1.0 + 1e-12)) continue; // .7 + .3 may round above 1
            char part[64];
            std::snprintf(part, sizeof part, "%s%s %g", over.empty() ? "" : ", ", channel[c], sum[c]);
            over += part;
        }
        if (over.empty()) continue;
        out.push_back("material '" + m.name + "': diffuse + specular > 1 (" + over +
                      "): it reflects more light than it receives; kept as written, its lobe "
                      "probabilities scaled to add up to 1");
    }
    return out;
}

} // namespace photon
