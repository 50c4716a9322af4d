// photon-check's diagnostic features and the signatures of the known mistakes. See diagnosis.hpp.
#include "diagnosis.hpp"

#include <photon/stats/two_sample.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace photon::check {

const char* describe(mistake m) noexcept {
    switch (m) {
    case mistake::front_plane_hits_ignored: return "plane hits in front of the image plane (z > 0) ignored";
    case mistake::distance_cap: return "a distance cap checked before the segment is added";
    case mistake::opaque_first_hit: return "caustic photons stuck at an opaque first hit";
    case mistake::negated_reflect: return "a reflect() that returns the negated mirror direction";
    case mistake::downward_emission: return "photons emitted downward only";
    case mistake::snell_refraction: return "Snell's law used where the spec changes the sign";
    }
    return "?";
}

const char* identifier(mistake m) noexcept {
    switch (m) {
    case mistake::front_plane_hits_ignored: return "front_plane_hits_ignored";
    case mistake::distance_cap: return "distance_cap";
    case mistake::opaque_first_hit: return "opaque_first_hit";
    case mistake::negated_reflect: return "negated_reflect";
    case mistake::downward_emission: return "downward_emission";
    case mistake::snell_refraction: return "snell_refraction";
    }
    return "?";
}

std::vector<const proportion*> diagnostic_features::all() const {
    std::vector<const proportion*> out{&caustic_front,  &global_front,         &global_above_light,
                                       &caustic_direct, &global_behind_mirror, &global_far};
    if (caustic_near_focus) out.push_back(&*caustic_near_focus);
    return out;
}

namespace {

/// A feature names a mistake only beyond this z (one-sided p < 3.2e-5 each) ...
constexpr double signature_z = 4.0;
/// ... and with at least this many reference photons behind the share.
constexpr double min_reference_count = 50.0;

std::string format(const char* pattern, auto... values) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, pattern, values...);
    return buffer;
}

/// How many of the placed points in `population(point, surface)` have `property(point, surface)`,
/// in the files and in the reference.
template <class Population, class Property>
proportion measure(std::string name, const placed_photons& file, const placed_photons& reference,
                   Population population, Property property) {
    proportion f;
    f.name = std::move(name);
    const auto count = [&](const placed_photons& p, double& total, double& having) {
        for (std::size_t i = 0; i < p.points.size(); ++i) {
            if (p.surface[i] == no_surface || !population(p.points[i], p.surface[i])) continue;
            total += 1.0;
            if (property(p.points[i], p.surface[i])) having += 1.0;
        }
    };
    count(file, f.file_total, f.file_count);
    count(reference, f.reference_total, f.reference_count);
    f.z = stats::two_proportion_z(f.file_count, f.file_total, f.reference_count, f.reference_total);
    return f;
}

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const auto i = static_cast<std::size_t>(std::clamp(q * double(values.size()), 0.0, double(values.size() - 1)));
    return values[i];
}

} // namespace

diagnostic_features measure_features(const feature_inputs& in) {
    const auto& surfaces = in.surfaces;
    const auto& lights = in.scene.lights();
    double light_top = -std::numeric_limits<double>::infinity();
    for (const auto& l : lights) light_top = std::max(light_top, l.location.y);
    const auto light_distance = [&](const dvec3& x) {
        double d = std::numeric_limits<double>::infinity();
        for (const auto& l : lights) d = std::min(d, glm::length(x - l.location));
        return d;
    };
    const auto on_plane = [&](const dvec3&, std::size_t s) { return surfaces[s].is_plane(); };
    const auto every = [](const dvec3&, std::size_t) { return true; };
    const auto in_front = [](const dvec3& x, std::size_t) { return x.z > 0.0; };
    // Lit directly: the first thing a ray from some light toward x meets is x's surface at x.
    const auto direct = [&](const dvec3& x, std::size_t s) {
        for (const auto& l : lights) {
            const dvec3 to = x - l.location;
            const double distance = glm::length(to);
            if (!(distance > 0.0)) continue;
            const auto h = in.scene.closest_hit(ray_t(l.location, to / distance));
            if (h && h->surface == s && (surfaces[s].is_plane() || std::fabs(h->t - distance) <= 1e-3 * distance))
                return true;
        }
        return false;
    };
    // Behind a mirror: on the side of some plane with Ks > 0 that no light is on.
    std::vector<std::size_t> mirrors;
    for (std::size_t s = 0; s < surfaces.size(); ++s)
        if (surfaces[s].is_plane() && in.description.materials[surfaces[s].material].ks() > 0.0) mirrors.push_back(s);
    const auto behind_mirror = [&](const dvec3& x, std::size_t on) {
        for (std::size_t m : mirrors) {
            if (m == on) continue;
            const surface& p = surfaces[m];
            const double side = glm::dot(p.unit_normal, x - p.point);
            bool any_light_there = false;
            for (const auto& l : lights)
                if (glm::dot(p.unit_normal, l.location - p.point) * side > 0.0) any_light_there = true;
            if (!any_light_there && std::fabs(side) > tolerance(x)) return true;
        }
        return false;
    };

    diagnostic_features f;
    // z > 0 plane hits ignored: nothing can stick on a plane at z > 0.
    f.caustic_front = measure("caustic photons on planes: at z > 0", in.caustic, in.caustic_reference, on_plane, in_front);
    f.global_front = measure("global photons on planes: at z > 0", in.global, in.global_reference, on_plane, in_front);
    // Downward emission: among global photons at points lit directly (and at z <= 0, which the
    // z > 0 mistake leaves alone), those above the light can come straight from it only if it
    // emits upward; bounces (the only paths the other mistakes change) bring few of them.
    f.global_above_light = measure(
        "global photons lit directly at z <= 0: above the highest light", in.global, in.global_reference,
        [&](const dvec3& x, std::size_t s) { return x.z <= 0.0 && direct(x, s); },
        [&](const dvec3& x, std::size_t) { return x.y > light_top; });
    // Opaque first hits stored: such photons are lit directly by construction.
    f.caustic_direct = measure("caustic photons: lit directly by a light", in.caustic, in.caustic_reference, every, direct);
    // Negated reflect: a mirror bounce off a plane crosses it.
    f.global_behind_mirror = measure("global photons: behind a mirror plane (Ks > 0)", in.global, in.global_reference,
                                     every, behind_mirror);
    // The distance cap: paths longer than the cap are cut at their next bounce.
    std::vector<double> distances;
    for (const dvec3& x : in.global_reference.points) distances.push_back(light_distance(x));
    const double far = quantile(distances, 0.975);
    f.global_far = measure(format("global photons: farther than %.4g from the lights", far), in.global,
                           in.global_reference, every,
                           [&](const dvec3& x, std::size_t) { return light_distance(x) > far; });
    // Snell: the focus spreads. Only photons not lit directly count: the spec's caustic reaches
    // the focus through the glass, and opaque first hits (lit directly by construction) must not
    // dilute the share.
    if (in.focus) {
        const focus_disc disc = *in.focus;
        const surface& s = surfaces[disc.surface];
        f.caustic_near_focus = measure(
            format("caustic photons on %s not lit directly: within %.3g of the reference centroid", s.name.c_str(),
                   disc.radius),
            in.caustic, in.caustic_reference,
            [&](const dvec3& x, std::size_t i) { return i == disc.surface && !direct(x, i); },
            [&](const dvec3& x, std::size_t) {
                double a = 0.0, b = 0.0;
                s.coordinates(x, a, b);
                return std::hypot(a - disc.centre[0], b - disc.centre[1]) <= disc.radius;
            });
    }
    return f;
}

/// Signatures of the known mistakes, from how each one changes where photons go. A feature counts
/// only with a two-proportion |z| > 4 and enough reference photons to estimate it (>= 50); the
/// size thresholds are set by each mistake's mechanism, not fitted to the simulations:
/// - z > 0 plane hits ignored: the share at z > 0 falls to ~0 (below a tenth of the reference's);
/// - downward emission: the directly lit share above the light falls below half the reference's;
/// - opaque first hits stored: the directly lit share exceeds twice the reference's plus 10 points;
/// - negated reflect: behind a plane with Kd = .7 and Ks = .3 the share of bounces that cross it
///   goes from Kd/2 = .35 to Kd/2 + Ks = .65; named above 1.5 times the reference's share;
/// - Snell instead of the sign change: photons barely bend at ior ~ 1, so the focus spreads into
///   the object's shadow: fewer than half the reference's share within its median radius;
/// - a distance cap tested before the segment is added: beyond the reference's 97.5% distance
///   quantile fewer than 0.85 of its share, and no other change of the global paths (a mistake
///   that changes them thins the far field too; against a reference that makes the mistakes
///   photon-check can simulate, those no longer count).
std::vector<likely_cause> diagnose(const diagnostic_features& f, const std::vector<mistake>& given) {
    const auto look_for = [&](mistake m) { return std::find(given.begin(), given.end(), m) == given.end(); };
    const auto usable = [](const proportion& p) { return p.reference_count >= min_reference_count; };
    const auto lower = [&](const proportion& p, double ratio) {
        return usable(p) && p.z < -signature_z && p.file_share() < ratio * p.reference_share();
    };
    const auto higher = [&](const proportion& p, double ratio, double plus) {
        return usable(p) && p.z > signature_z && p.file_share() > ratio * p.reference_share() + plus;
    };
    std::string against = "the spec run";
    for (std::size_t i = 0; i < given.size(); ++i)
        against += std::string(i == 0 ? " that also makes " : " and ") + identifier(given[i]);
    const auto shares = [&](const proportion& p) {
        return format("%s: %.2f%% in the files, %.2f%% in %s (z = %.1f)", p.name.c_str(), 100.0 * p.file_share(),
                      100.0 * p.reference_share(), against.c_str(), p.z);
    };
    std::vector<likely_cause> causes;
    const auto name = [&](mistake m, std::string evidence) {
        if (look_for(m)) causes.push_back({m, std::move(evidence)});
    };
    if (lower(f.caustic_front, 0.1)) name(mistake::front_plane_hits_ignored, shares(f.caustic_front));
    else if (lower(f.global_front, 0.1)) name(mistake::front_plane_hits_ignored, shares(f.global_front));
    const bool downward = lower(f.global_above_light, 0.5);
    const bool negated = higher(f.global_behind_mirror, 1.5, 0.0);
    // Global paths changed by something other than a cap: a mistake that changes them, or the
    // behind-mirror share off by the factor the negated-reflect signature uses, either way (a
    // different diffuse law, e.g.); the cap cuts only paths that went 100 before a bounce, which
    // crossings of a mirror next to the room rarely are.
    const proportion& behind = f.global_behind_mirror;
    const bool behind_changed = usable(behind) && std::fabs(behind.z) > signature_z &&
                                (behind.file_share() > 1.5 * behind.reference_share() ||
                                 behind.file_share() < behind.reference_share() / 1.5);
    const bool front = !causes.empty();
    if (!front && !(downward && look_for(mistake::downward_emission)) && !negated && !behind_changed &&
        lower(f.global_far, 0.85))
        name(mistake::distance_cap, shares(f.global_far));
    if (higher(f.caustic_direct, 2.0, 0.10)) name(mistake::opaque_first_hit, shares(f.caustic_direct));
    if (negated) name(mistake::negated_reflect, shares(f.global_behind_mirror));
    if (downward) name(mistake::downward_emission, shares(f.global_above_light));
    if (f.caustic_near_focus && lower(*f.caustic_near_focus, 0.5))
        name(mistake::snell_refraction, shares(*f.caustic_near_focus) + "; the caustic is spread, not focused");
    return causes;
}

} // namespace photon::check
