#pragma once
// Shared by the photon-check tests: airball, photon runs of each model, the checker's options.
#include "mistakes.hpp"

#include <check.hpp>

#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>

#include <string>
#include <utility>
#include <vector>

namespace photon::test {

using check_scene = scene<sphere, plane>;

/// Caustic and global positions of one run.
struct photon_files {
    std::vector<dvec3> caustic, global;
};

inline const scene_description& airball() {
    static const scene_description d = read_scene_file(std::string(PHOTON_SCENES_DIR) + "/airball.txt");
    return d;
}
inline const check_scene& airball_scene() {
    static const check_scene s = make_scene<check_scene>(airball());
    return s;
}

/// n photons of each kind from the library's tracer over Scene with Bundle.
template <class Bundle, class Scene>
photon_files library_run(const Scene& s, std::size_t n, std::uint64_t seed) {
    photon_tracer<Scene, Bundle> tracer(s, {.seed = seed});
    photon_files out;
    for (const auto& p : tracer.shoot_caustic(n).photons) out.caustic.push_back(p.position());
    for (const auto& p : tracer.shoot_global(n).photons) out.global.push_back(p.position());
    return out;
}

/// n photons of each kind from the spec tracer with any combination of mistakes, on airball.
inline photon_files mistaken_run(const mistakes& m, std::size_t n, std::uint64_t seed) {
    auto [caustic, global] = mistaken_shoot(airball_scene(), m, n, seed);
    return {std::move(caustic), std::move(global)};
}

/// The reference seed the tests judge against (files come from other seeds).
inline constexpr std::uint64_t reference_seed = 1;

inline check::check_report judge(const photon_files& f) {
    check::check_options o;
    o.seed = reference_seed;
    return check::check_photons(airball(), f.caustic, f.global, o);
}

} // namespace photon::test
