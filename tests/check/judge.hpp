#pragma once
// How the photon-check tests judge files: against one shared reference run, and the figures they
// print. Kept apart from support.hpp (the photon runs, which the path-walk rewrite replaces).
#include "support.hpp"

#include <check.hpp>
#include <report.hpp>

#include <cstdio>

namespace photon::test {

/// The checker's options in the tests: the tool's defaults, reference seed `reference_seed`.
inline check::check_options judge_options() {
    check::check_options o;
    o.seed = reference_seed;
    return o;
}

/// The files judged on airball, as `judge` judges them, but with the reference run (100,000
/// photons of each kind, unless a file has more) computed once and shared by the tests:
/// `run_reference` is what `check_photons` calls.
inline check::check_result judge_shared(const photon_files& f) {
    const check::check_options o = judge_options();
    if (f.caustic.size() > o.reference_size || f.global.size() > o.reference_size) return judge(f);
    static const check::reference_photons reference = check::run_reference(airball(), o, 0, 0);
    return check::check_photons(airball(), reference, f.caustic, f.global, o);
}

/// Prints the diagnostic features of a result (file share, reference share, z), for the docs.
inline void print_features(const check::check_result& r) {
    const auto table = [](const check::diagnostic_features& features) {
        for (const check::proportion* f : features.all())
            std::printf("    %-84s %7.3f%% %7.3f%% z %7.1f\n", f->name.c_str(), 100.0 * f->file_share(),
                        100.0 * f->reference_share(), f->z);
    };
    table(r.features);
    if (!r.features_given_simulated) return;
    std::printf("  against a reference that makes the simulated mistakes too:\n");
    table(*r.features_given_simulated);
}

} // namespace photon::test
