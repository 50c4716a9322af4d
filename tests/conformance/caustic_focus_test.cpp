// The caustic on airball: the spec's sign-changed refraction focuses the caustic photons on the
// floor beneath the transparent sphere, on the far side from the light, and the focus moves
// opposite to the light. Snell's law at the same ior (1.000293) hardly bends them, so its patch
// is wider; Snell at ior 1.5 focuses too.
//
// These are not tests of a null hypothesis but of geometry: each criterion has a margin of many
// standard errors at 10,000 photons (the centroid's standard error is rms / sqrt(n) ~ 0.015 scene
// units; the spreads differ by 25 % or more, their standard error is ~1 %), so the fixed seed
// is reported but no significance level applies.
#include "support/tracer_options.hpp"

#include <photon/photon.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <string>

namespace {
using scene_t = photon::scene<photon::sphere, photon::plane>;
constexpr std::size_t caustic_photons = 10'000;
constexpr std::uint64_t seed = 7;
const photon::dvec3 sphere_center{4, 2, -1}; // airball's "vitreous"
constexpr double sphere_radius = 2;

struct patch {
    double x = 0, z = 0, rms = 0; // centroid on the floor and rms distance from it
    std::size_t on_floor = 0, stored = 0;
};

template <class Bundle>
patch caustic_patch(photon::dvec3 light, double ior) {
    photon::scene_description d = photon::read_scene_file(PHOTON_SCENES_DIR "/airball.txt");
    REQUIRE(d.lights.size() == 1);
    d.lights[0].location = light;
    for (auto& m : d.materials)
        if (m.transmissive()) m.ior = ior;
    const scene_t s = photon::make_scene<scene_t>(d);
    std::uint32_t floor = 0;
    for (std::uint32_t i = 0; i < s.surfaces().size(); ++i)
        if (s.surfaces()[i].name == "floor") floor = i;
    photon::photon_tracer<scene_t, Bundle> tracer(s, photon::test::options_with(seed));
    const auto r = tracer.shoot_caustic(caustic_photons);
    patch out;
    out.stored = r.photons.size();
    double sx = 0, sz = 0, sxx = 0, szz = 0;
    for (const auto& p : r.photons) {
        REQUIRE(photon::is_finite(p.position()));
        if (p.surface() != floor) continue;
        ++out.on_floor;
        sx += p.position().x, sz += p.position().z;
        sxx += p.position().x * p.position().x, szz += p.position().z * p.position().z;
    }
    const double n = static_cast<double>(out.on_floor);
    out.x = sx / n, out.z = sz / n;
    out.rms = std::sqrt(sxx / n - out.x * out.x + szz / n - out.z * out.z);
    WARN("caustic, light (" << light.x << ", " << light.y << ", " << light.z << "), ior " << ior << ": "
                            << out.on_floor << " of " << out.stored << " on the floor, centroid (" << out.x
                            << ", " << out.z << "), rms " << out.rms);
    return out;
}

using snell_bundle = photon::spec_bundle::with_refraction<photon::snell_refraction>;

// Beneath the sphere: within its radius of the centre's foot, horizontally. On the far side:
// the centroid and the light are on opposite sides of the centre's foot.
void check_beneath_far_side(const patch& p, photon::dvec3 light) {
    const double dx = p.x - sphere_center.x, dz = p.z - sphere_center.z;
    CHECK(p.on_floor * 2 > p.stored); // most caustic photons land on the floor
    CHECK(std::hypot(dx, dz) < sphere_radius);
    CHECK(dx * (light.x - sphere_center.x) + dz * (light.z - sphere_center.z) < 0.0);
}
} // namespace

TEST_CASE("caustic focus on airball: beneath the sphere, opposite the light, moving against it", "[conformance][caustic]") {
    INFO("seed " << seed << ", " << caustic_photons << " caustic photons a run");
    const photon::dvec3 original{4, 4.3, 1};
    const photon::dvec3 moved[] = {{2.5, 4.3, 1}, {5.5, 4.3, 1}, {4, 4.3, 0.5}};
    const patch home = caustic_patch<photon::spec_bundle>(original, 1.000293);
    check_beneath_far_side(home, original);
    for (const auto& light : moved) {
        INFO("light moved to (" << light.x << ", " << light.y << ", " << light.z << ")");
        const patch p = caustic_patch<photon::spec_bundle>(light, 1.000293);
        check_beneath_far_side(p, light);
        // The focus moves opposite to the light's move.
        CHECK((p.x - home.x) * (light.x - original.x) + (p.z - home.z) * (light.z - original.z) < 0.0);
    }
}

TEST_CASE("caustic spread: spec tighter than Snell at ior 1.000293, Snell at ior 1.5 focuses", "[conformance][caustic]") {
    INFO("seed " << seed << ", " << caustic_photons << " caustic photons a run");
    const photon::dvec3 light{4, 4.3, 1};
    const patch spec = caustic_patch<photon::spec_bundle>(light, 1.000293);
    const patch snell_air = caustic_patch<snell_bundle>(light, 1.000293);
    const patch snell_glass = caustic_patch<snell_bundle>(light, 1.5);
    CHECK(spec.rms < snell_air.rms);
    check_beneath_far_side(snell_glass, light);
    CHECK(snell_glass.rms < snell_air.rms);
}
