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

namespace detail {
template <class Refraction, class Directions, class Scene>
photon_files mistaken_run_over(const Scene& s, const mistakes& m, std::size_t n, std::uint64_t seed) {
    mistaken_tracer<Scene, Refraction, Directions> tracer(s, m, seed);
    photon_files out;
    out.caustic = tracer.shoot(photon_kind::caustic, n);
    out.global = tracer.shoot(photon_kind::global, n);
    return out;
}
template <class Refraction, class Scene>
photon_files mistaken_run_with(const Scene& s, const mistakes& m, std::size_t n, std::uint64_t seed) {
    return m.downward_emission ? mistaken_run_over<Refraction, downward_directions>(s, m, n, seed)
                               : mistaken_run_over<Refraction, spec_directions>(s, m, n, seed);
}
template <class Scene>
photon_files mistaken_run_on(const Scene& s, const mistakes& m, std::size_t n, std::uint64_t seed) {
    return m.snell_refraction ? mistaken_run_with<course_snell_refraction>(s, m, n, seed)
                              : mistaken_run_with<spec_refraction>(s, m, n, seed);
}
} // namespace detail

/// n photons of each kind on airball from the spec tracer with the mistakes `m`, seed `seed`.
inline photon_files mistaken_run(const mistakes& m, std::size_t n, std::uint64_t seed) {
    if (!m.front_plane_hits_ignored) return detail::mistaken_run_on(airball_scene(), m, n, seed);
    const front_blind_scene<check_scene> blind(airball_scene());
    return detail::mistaken_run_on(blind, m, n, seed);
}

/// The reference seed the tests judge against (files come from other seeds).
inline constexpr std::uint64_t reference_seed = 1;

inline check::check_report judge(const photon_files& f) {
    check::check_options o;
    o.seed = reference_seed;
    return check::check_photons(airball(), f.caustic, f.global, o);
}

} // namespace photon::test
