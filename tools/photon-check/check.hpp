#pragma once
/// \file
/// photon-check's judgement of two photon files (caustic and global, `x y z` a line) against a
/// scene, as a library. The steps are functions, and the judgement is a value (`check_result`)
/// that report.hpp writes as text or JSON. How it decides (see docs/conformance.md, "Grading a
/// photon file with photon-check"):
/// 1. `place_photons` (surfaces.hpp): every photon must lie on a surface of the scene, within the tolerance of
///    surfaces.hpp, decided exactly with CGAL; any photon off every surface fails the files;
/// 2. `run_reference`: the library's own spec run (`photon_tracer<scene, spec_bundle>`, seed
///    `seed`) gives a reference of max(file count, `reference_size`) photons of each kind;
/// 3. the tests of each kind: per kind, two-sample chi-square tests of homogeneity compare the files with it:
///    photons per surface, per cell of an 8 x 8 equal-count grid on each main surface (>= 5% of
///    the reference's photons), per distance shell from the lights; for caustic photons also the
///    centroid on the main caustic surface (a two-sample test of equal 2-D means, within the
///    reference's central 98% box). The family of tests has level `alpha` (Sidak: each test at
///    1 - (1 - alpha)^(1/m));
/// 4. `measure_features` and `diagnose` (diagnosis.hpp): a failure whose signature matches a
///    known mistake (spec-notes, "Not reproduced") names it. When a mistake photon-check can
///    simulate is named (simulated.hpp: downward emission and z > 0 plane hits ignored, then
///    negated reflect), the others are looked for again against a reference that makes it too,
///    so that one mistake's effect is not read as another's.
#include "diagnosis.hpp"
#include "surfaces.hpp"

#include <photon/math/vec.hpp>
#include <photon/scene/description.hpp>
#include <photon/stats/chi_square.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace photon::check {

/// How to judge.
struct check_options {
    std::uint64_t seed = 1;               ///< the reference run's seed (spec: the srand seed)
    std::size_t reference_size = 100'000; ///< at least this many reference photons of each kind
    double alpha = 0.001;                 ///< the family-wise level of the statistical tests
    int max_bounce = 5;                   ///< the reference run's bounce limit
    std::string caustic_label = "caustic"; ///< how the report names the files
    std::string global_label = "global";
};

/// Empty when the options can be used, else what is wrong with the first bad one (checked before
/// any work: alpha in (0, 0.5], max_bounce in [0, 1000], reference_size >= 1).
[[nodiscard]] std::string invalid_option(const check_options& o);

/// A photon off every surface, as the report lists it.
struct off_surface_photon {
    std::size_t line = 0;    ///< 1-based, in its file
    dvec3 position{0.0};
    double distance = 0.0;   ///< to the nearest surface (in double)
    std::string nearest;     ///< that surface's name
    double tolerance = 0.0;  ///< the tolerance at the photon
};

/// Counts of one kind of photon.
struct kind_counts {
    std::size_t photons = 0;
    std::size_t off_surface = 0;
    std::vector<std::size_t> per_surface; ///< by surface index
    std::size_t reference_photons = 0;
    std::vector<std::size_t> reference_per_surface;
    std::vector<off_surface_photon> first_off; ///< the first few photons off every surface (<= 5)
};

/// One statistical test of the family.
struct test_line {
    std::string name;
    stats::chi_square_result outcome;
    bool rejected = false;
};

/// The caustic centroids on the main caustic surface (within the reference's central 98% box).
struct centroids {
    std::string surface;
    dvec3 file{0.0}, reference{0.0};
};

/// A surface as the report names it.
struct surface_summary {
    std::string name;
    bool is_plane = true;
};

/// The judgement, everything a report says.
struct check_result {
    std::string scene_file;
    std::vector<surface_summary> surfaces;
    std::size_t lights = 0;
    check_options options;
    kind_counts caustic, global;
    std::vector<test_line> tests;
    double per_test_level = 0.0;          ///< Sidak level of each test
    std::optional<centroids> focus;       ///< when the caustic has a focus on a plane
    diagnostic_features features;         ///< against the spec run
    /// The mistakes simulated in a second reference run, and the features against it (when any).
    std::vector<mistake> simulated;
    std::optional<diagnostic_features> features_given_simulated;
    bool pass = false;
    std::vector<std::string> reasons;     ///< why it failed, one sentence each
    std::vector<likely_cause> causes;     ///< known mistakes whose signature the failure has
};
/// The former name of check_result (kept while tests/check/support.hpp is rewritten elsewhere).
using check_report = check_result;

/// The reference: the library's spec run, placed on the surfaces.
struct reference_photons {
    placed_photons caustic, global;
};

/// Step 2: at least `caustic_count` caustic and `global_count` global reference photons (the
/// options' reference_size at least), seed and bounce limit from the options; `simulate`: the
/// mistakes of simulated.hpp to make (downward emission, z > 0 hits ignored, negated reflect;
/// others are ignored).
[[nodiscard]] reference_photons run_reference(const scene_description& scene, const check_options& options,
                                              std::size_t caustic_count, std::size_t global_count,
                                              const std::vector<mistake>& simulate = {});

/// Judges the photons against a reference run before (with at least the files' counts). Throws
/// `parse_error` for a scene it cannot judge (a mesh object, no light).
[[nodiscard]] check_result check_photons(const scene_description& scene, const reference_photons& reference,
                                         const std::vector<dvec3>& caustic, const std::vector<dvec3>& global,
                                         const check_options& options = {});

/// Runs the reference, then judges.
[[nodiscard]] check_result check_photons(const scene_description& scene, const std::vector<dvec3>& caustic,
                                         const std::vector<dvec3>& global, const check_options& options = {});

} // namespace photon::check
