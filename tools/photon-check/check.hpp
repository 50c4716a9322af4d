#pragma once
/// \file
/// photon-check's judgement of two photon files (caustic and global, `x y z` a line) against a
/// scene, as a library: `check_photons` does everything the command does except reading files and
/// printing. How it decides (see docs/conformance.md, "Grading a photon file with photon-check"):
/// 1. every photon must lie on a surface of the scene, within the tolerance of surfaces.hpp,
///    decided exactly with CGAL; any photon off every surface fails the files;
/// 2. the library's own spec run (`photon_tracer<scene, spec_bundle>`, seed `seed`) gives a
///    reference of max(file count, `reference_size`) photons of each kind; per kind, two-sample
///    chi-square tests of homogeneity compare the files with it: photons per surface, and photons
///    per cell of an 8 x 8 equal-count grid on each main surface (>= 5% of the reference's
///    photons); for caustic photons also the centroid on the main caustic surface (a two-sample
///    test of equal 2-D means, within the reference's central 98% box). The family of tests has
///    level `alpha` (Sidak: each test at 1 - (1 - alpha)^(1/m));
/// 3. a failure whose signature matches a known mistake (spec-notes, "Not reproduced") names it.
#include "surfaces.hpp"
#include "statistics.hpp"

#include <photon/math/vec.hpp>
#include <photon/scene/description.hpp>

#include <cstddef>
#include <cstdint>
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

/// The known mistakes a report can name.
enum class mistake {
    front_plane_hits_ignored, ///< plane hits in front of the image plane (z > 0) ignored
    distance_cap,             ///< a distance cap checked before the segment is added
    opaque_first_hit,         ///< caustic photons stuck at an opaque first hit
    negated_reflect,          ///< a reflect() that returns the negated mirror direction
    downward_emission,        ///< photons emitted downward only
    snell_refraction,         ///< Snell's law used where the spec changes the sign
};

/// The mistake in words.
[[nodiscard]] const char* describe(mistake m) noexcept;

/// One statistical test of the family.
struct test_line {
    std::string name;
    test_outcome outcome;
    bool rejected = false;
};

/// A likely cause, and the evidence for it.
struct likely_cause {
    mistake what;
    std::string evidence;
};

/// One diagnostic feature: a proportion in the files and in the reference.
struct feature {
    std::string name;
    double file_count = 0.0, file_total = 0.0;
    double reference_count = 0.0, reference_total = 0.0;
    double z = 0.0; ///< two-proportion z of file minus reference
    [[nodiscard]] double file_share() const { return file_total > 0.0 ? file_count / file_total : 0.0; }
    [[nodiscard]] double reference_share() const {
        return reference_total > 0.0 ? reference_count / reference_total : 0.0;
    }
};

/// Counts of one kind of photon.
struct kind_counts {
    std::size_t photons = 0;
    std::size_t off_surface = 0;
    std::vector<std::size_t> per_surface; ///< by surface index
    std::size_t reference_photons = 0;
    std::vector<std::size_t> reference_per_surface;
};

/// The verdict.
struct check_report {
    bool pass = false;
    std::vector<std::string> reasons; ///< why it failed, one sentence each
    std::vector<likely_cause> causes; ///< known mistakes whose signature the failure has
    std::vector<test_line> tests;
    std::vector<feature> features;
    kind_counts caustic, global;
    double per_test_level = 0.0;
    std::string text; ///< the readable report, ending in PASS or FAIL
};

/// Judges the photons against the scene. Throws `parse_error` for a scene it cannot judge (a mesh
/// object, no light).
[[nodiscard]] check_report check_photons(const scene_description& scene, const std::vector<dvec3>& caustic,
                                         const std::vector<dvec3>& global, const check_options& options = {});

} // namespace photon::check
