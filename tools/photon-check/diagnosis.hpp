#pragma once
/// \file
/// photon-check's diagnosis: the known mistakes of public implementations (spec-notes, "Not
/// reproduced"), the diagnostic features (proportions in the files against the reference's, one
/// named member each), how they are measured, and `diagnose`, which names the mistakes whose
/// signatures the features show. Each feature is chosen so that the other mistakes leave it alone
/// (see diagnosis.cpp for the mechanism behind each), so that the names hold when mistakes combine.
#include "surfaces.hpp"

#include <photon/math/vec.hpp>
#include <photon/scene/description.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace photon::check {

/// The scene photon-check traces: spheres and planes.
using traced_scene = scene<sphere, plane>;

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
/// The mistake as an identifier (the enumerator's name), for machine-readable reports.
[[nodiscard]] const char* identifier(mistake m) noexcept;

/// A likely cause, and the evidence for it.
struct likely_cause {
    mistake what;
    std::string evidence;
};

/// One diagnostic feature: how many of the photons in a population have a property, in the files
/// and in the reference, and the two-proportion z of file minus reference.
struct proportion {
    std::string name;
    double file_count = 0.0, file_total = 0.0;
    double reference_count = 0.0, reference_total = 0.0;
    double z = 0.0;
    [[nodiscard]] double file_share() const { return file_total > 0.0 ? file_count / file_total : 0.0; }
    [[nodiscard]] double reference_share() const {
        return reference_total > 0.0 ? reference_count / reference_total : 0.0;
    }
};

/// The diagnostic features, one per known mistake (and the far field, for the distance cap).
struct diagnostic_features {
    proportion caustic_front;        ///< caustic photons on planes: share at z > 0
    proportion global_front;         ///< global photons on planes: share at z > 0
    proportion global_above_light;   ///< global photons lit directly at z <= 0: share above the highest light
    proportion caustic_direct;       ///< caustic photons: share lit directly by a light
    proportion global_behind_mirror; ///< global photons: share behind a mirror plane (Ks > 0)
    proportion global_far;           ///< global photons: share beyond the reference's 97.5% distance from the lights
    std::optional<proportion> caustic_near_focus; ///< caustic photons not lit directly: share near the focus
    /// The features in report order.
    [[nodiscard]] std::vector<const proportion*> all() const;
};

/// The caustic's focus: a disc of the reference's median radius about its centroid on a plane.
struct focus_disc {
    std::size_t surface = 0;
    double centre[2] = {0.0, 0.0}; ///< in the surface's (u, v) coordinates
    double radius = 0.0;
};

/// What the features are measured from.
struct feature_inputs {
    const scene_description& description;
    const std::vector<surface>& surfaces;
    const traced_scene& scene;
    const placed_photons &caustic, &global;                     ///< the files
    const placed_photons &caustic_reference, &global_reference; ///< the reference run
    std::optional<focus_disc> focus;
};

/// Measures every feature.
[[nodiscard]] diagnostic_features measure_features(const feature_inputs& in);

/// The known mistakes whose signatures the features show, in the order of the enum. Mistakes in
/// `given` are already known (the reference made them too): they are not looked for, and do not
/// count as other changes.
[[nodiscard]] std::vector<likely_cause> diagnose(const diagnostic_features& f, const std::vector<mistake>& given = {});

} // namespace photon::check
