#pragma once
/// \file
/// Materials and lights as the scene file gives them. Colours are RGB triples and may exceed 1
/// (the course ray tracer divides ambient light by path length).
#include <photon/math/vec.hpp>

#include <string>

namespace photon {

/// A surface material. Unset values are 0, an unset `ior` is 1.
struct material {
    std::string name;
    dvec3 ambient{0.0};
    dvec3 diffuse{0.0};
    dvec3 specular{0.0};
    double alpha = 0.0; ///< > 0 makes the material transmissive (caustic photons refract)
    double ior = 1.0;   ///< index of refraction of the material's inside

    /// Photons refract through it (spec: `alpha > 0`).
    [[nodiscard]] bool transmissive() const noexcept { return alpha > 0.0; }
    /// Probability of a diffuse bounce in the roulette: mean of the diffuse RGB.
    [[nodiscard]] double kd() const noexcept { return mean(diffuse); }
    /// Probability of a mirror bounce in the roulette: mean of the specular RGB.
    [[nodiscard]] double ks() const noexcept { return mean(specular); }
};

/// A point light. Photons start at `location`; `emissivity` is its RGB power.
struct light {
    std::string name;
    dvec3 location{0.0};
    dvec3 emissivity{0.0};
};

} // namespace photon
