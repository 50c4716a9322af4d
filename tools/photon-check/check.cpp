// photon-check's judgement: the reference run, the tests, the signatures of known mistakes, and
// the readable report. See check.hpp for what is decided how.
#include "check.hpp"

#include <photon/core/parse_error.hpp>
#include <photon/scene/build.hpp>
#include <photon/trace/tracer.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>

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

namespace {

using scene_type = scene<sphere, plane>;

/// The grid: 8 bins of the first coordinate, then 8 of the second within each (equal reference counts).
constexpr int grid_bins = 8;
/// A feature names a mistake only beyond this z (one-sided p < 3.2e-5 each).
constexpr double signature_z = 4.0;

std::string format(const char* pattern, auto... values) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, pattern, values...);
    return buffer;
}

/// Photons of one kind, placed on the surfaces.
struct placed {
    std::vector<dvec3> points;
    std::vector<std::size_t> surface; ///< per point, or no_surface
};

placed place(const std::vector<surface>& surfaces, const std::vector<dvec3>& points) {
    placed out;
    out.points = points;
    out.surface.reserve(points.size());
    for (const dvec3& x : points) out.surface.push_back(surface_of(surfaces, x));
    return out;
}

std::vector<double> per_surface(const placed& p, std::size_t surfaces) {
    std::vector<double> counts(surfaces, 0.0);
    for (std::size_t s : p.surface)
        if (s != no_surface) counts[s] += 1.0;
    return counts;
}

/// q-quantile of a sorted vector (nearest rank).
double quantile(const std::vector<double>& sorted, double q) {
    if (sorted.empty()) return 0.0;
    const auto i = static_cast<std::size_t>(std::clamp(q * double(sorted.size()), 0.0, double(sorted.size() - 1)));
    return sorted[i];
}

/// Equal-count edges (grid_bins - 1 inner edges) of a sample.
std::vector<double> edges_of(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    std::vector<double> edges;
    for (int k = 1; k < grid_bins; ++k) edges.push_back(quantile(values, double(k) / grid_bins));
    return edges;
}

std::size_t bin_of(const std::vector<double>& edges, double x) {
    return static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), x) - edges.begin());
}

/// An 8 x 8 equal-count grid of one surface, from the reference's photons on it.
struct grid {
    std::vector<double> a_edges;
    std::vector<std::vector<double>> b_edges; ///< per a-bin

    static grid of(const surface& s, const std::vector<dvec3>& reference_points) {
        std::vector<double> a(reference_points.size()), b(reference_points.size());
        for (std::size_t i = 0; i < reference_points.size(); ++i) s.coordinates(reference_points[i], a[i], b[i]);
        grid g;
        g.a_edges = edges_of(a);
        std::vector<std::vector<double>> per_bin(grid_bins);
        for (std::size_t i = 0; i < a.size(); ++i) per_bin[bin_of(g.a_edges, a[i])].push_back(b[i]);
        for (auto& values : per_bin) g.b_edges.push_back(edges_of(std::move(values)));
        return g;
    }
    std::size_t cell(const surface& s, const dvec3& x) const {
        double a = 0.0, b = 0.0;
        s.coordinates(x, a, b);
        const std::size_t i = bin_of(a_edges, a);
        return i * grid_bins + bin_of(b_edges[i], b);
    }
};

std::vector<dvec3> on(const placed& p, std::size_t s) {
    std::vector<dvec3> out;
    for (std::size_t i = 0; i < p.points.size(); ++i)
        if (p.surface[i] == s) out.push_back(p.points[i]);
    return out;
}

/// Surfaces with at least 5% (and 100) of the reference's photons.
std::vector<std::size_t> main_surfaces(const std::vector<double>& reference_counts) {
    const double total = std::accumulate(reference_counts.begin(), reference_counts.end(), 0.0);
    std::vector<std::size_t> out;
    for (std::size_t s = 0; s < reference_counts.size(); ++s)
        if (reference_counts[s] >= 0.05 * total && reference_counts[s] >= 100.0) out.push_back(s);
    return out;
}

/// Counts per grid cell over the main surfaces.
std::vector<double> cell_counts(const std::vector<surface>& surfaces, const std::vector<std::size_t>& mains,
                                const std::vector<grid>& grids, const placed& p) {
    std::vector<double> counts(mains.size() * grid_bins * grid_bins, 0.0);
    for (std::size_t i = 0; i < p.points.size(); ++i) {
        const auto it = std::find(mains.begin(), mains.end(), p.surface[i]);
        if (it == mains.end()) continue;
        const auto m = static_cast<std::size_t>(it - mains.begin());
        counts[m * grid_bins * grid_bins + grids[m].cell(surfaces[p.surface[i]], p.points[i])] += 1.0;
    }
    return counts;
}

/// A proportion feature: how many of `total(point, surface)` points satisfy `hit(point, surface)`.
template <class Total, class Hit>
feature proportion(std::string name, const placed& file, const placed& reference, Total total, Hit hit) {
    feature f;
    f.name = std::move(name);
    const auto count = [&](const placed& p, double& n, double& x) {
        for (std::size_t i = 0; i < p.points.size(); ++i) {
            if (p.surface[i] == no_surface || !total(p.points[i], p.surface[i])) continue;
            n += 1.0;
            if (hit(p.points[i], p.surface[i])) x += 1.0;
        }
    };
    count(file, f.file_total, f.file_count);
    count(reference, f.reference_total, f.reference_count);
    f.z = two_proportion_z(f.file_count, f.file_total, f.reference_count, f.reference_total);
    return f;
}

/// The caustic focus on the main caustic surface (a plane): the window, both centroids, the test.
struct focus {
    bool valid = false;
    std::size_t surface = 0;
    double box[2][2] = {{0, 0}, {0, 0}}; ///< [coordinate][low, high]
    moments_2d file, reference;
    test_outcome test;
    double radius50 = 0.0; ///< median distance of the reference's windowed photons from its centroid
};

dvec3 to_world(const surface& s, double a, double b) { return s.point + a * s.u_axis + b * s.v_axis; }

focus focus_of(const surface& s, std::size_t index, const std::vector<dvec3>& file_points,
               const std::vector<dvec3>& reference_points) {
    focus f;
    f.surface = index;
    if (!s.is_plane() || reference_points.size() < 100 || file_points.size() < 2) return f;
    std::vector<double> a, b;
    for (const dvec3& x : reference_points) {
        double u = 0.0, v = 0.0;
        s.coordinates(x, u, v);
        a.push_back(u);
        b.push_back(v);
    }
    std::vector<double> sa = a, sb = b;
    std::sort(sa.begin(), sa.end());
    std::sort(sb.begin(), sb.end());
    f.box[0][0] = quantile(sa, 0.01);
    f.box[0][1] = quantile(sa, 0.99);
    f.box[1][0] = quantile(sb, 0.01);
    f.box[1][1] = quantile(sb, 0.99);
    const auto windowed = [&](const std::vector<dvec3>& points) {
        std::vector<double> u, v;
        for (const dvec3& x : points) {
            double p = 0.0, q = 0.0;
            s.coordinates(x, p, q);
            if (p >= f.box[0][0] && p <= f.box[0][1] && q >= f.box[1][0] && q <= f.box[1][1]) {
                u.push_back(p);
                v.push_back(q);
            }
        }
        return std::pair{u, v};
    };
    const auto [fu, fv] = windowed(file_points);
    const auto [ru, rv] = windowed(reference_points);
    f.file = moments(fu, fv);
    f.reference = moments(ru, rv);
    if (fu.size() < 2) return f;
    f.test = equal_means(f.file, f.reference);
    std::vector<double> radii;
    for (std::size_t i = 0; i < ru.size(); ++i)
        radii.push_back(std::hypot(ru[i] - f.reference.mean[0], rv[i] - f.reference.mean[1]));
    std::sort(radii.begin(), radii.end());
    f.radius50 = quantile(radii, 0.5);
    f.valid = true;
    return f;
}

// Where each diagnostic feature sits in check_report::features.
enum feature_index : std::size_t {
    caustic_front = 0,   ///< caustic photons on planes at z > 0
    global_front,        ///< global photons on planes at z > 0
    global_above_light,  ///< global photons above the highest light
    caustic_direct,      ///< caustic photons lit directly
    global_behind_mirror,///< global photons behind a plane with Ks > 0
    global_far,          ///< global photons beyond the reference's 97.5% distance from the lights
    caustic_near_focus,  ///< caustic photons near the reference's centroid (when there is a focus)
};

/// Signatures of the known mistakes, from how each one changes where photons go. A feature counts
/// only with a two-proportion |z| > 4 and enough reference photons to estimate it (>= 50); the
/// size thresholds are set by each mistake's mechanism, not fitted to the simulations:
/// - z > 0 plane hits ignored: no photon can stick on a plane at z > 0, so the share there falls
///   to ~0 (below a tenth of the reference's);
/// - downward emission: a photon reaches a point above every light only after a bounce, so the
///   share of global photons up there falls below half the reference's;
/// - opaque first hits stored: most caustic photons become direct hits, so the directly lit share
///   exceeds twice the reference's plus 10 points;
/// - negated reflect: a mirror bounce off a plane crosses it instead, so behind a plane with
///   Kd = .7 and Ks = .3 the share of bounces goes from Kd/2 = .35 to Kd/2 + Ks = .65; named above
///   1.5 times the reference's share;
/// - Snell instead of the sign change: photons barely bend at ior ~ 1, so the focus spreads into
///   the object's shadow: fewer than half the reference's share within the reference's median
///   radius of its centroid (and not explained by direct hits);
/// - a distance cap tested before the segment is added: a path longer than the cap is cut at its
///   next bounce, so photons go missing far from the lights: beyond the reference's 97.5%
///   distance quantile fewer than 0.85 of its share. Other mistakes thin the far field too, so
///   this one is named only when no other signature is found.
void name_causes(check_report& report) {
    const auto& f = report.features;
    const auto usable = [&](std::size_t i) { return i < f.size() && f[i].reference_count >= 50.0; };
    const auto lower = [&](std::size_t i, double ratio) {
        return usable(i) && f[i].z < -signature_z && f[i].file_share() < ratio * f[i].reference_share();
    };
    const auto higher = [&](std::size_t i, double ratio, double plus) {
        return usable(i) && f[i].z > signature_z && f[i].file_share() > ratio * f[i].reference_share() + plus;
    };
    const auto shares = [&](std::size_t i) {
        return format("%s: %.2f%% in the files, %.2f%% in the spec run (z = %.1f)", f[i].name.c_str(),
                      100.0 * f[i].file_share(), 100.0 * f[i].reference_share(), f[i].z);
    };
    auto& causes = report.causes;
    for (std::size_t i : {std::size_t(caustic_front), std::size_t(global_front)})
        if (lower(i, 0.1)) {
            causes.push_back({mistake::front_plane_hits_ignored, shares(i)});
            break;
        }
    if (lower(global_above_light, 0.5)) {
        causes.push_back({mistake::downward_emission, shares(global_above_light)});
    }
    const bool direct_hits = higher(caustic_direct, 2.0, 0.10);
    if (direct_hits) causes.push_back({mistake::opaque_first_hit, shares(caustic_direct)});
    if (higher(global_behind_mirror, 1.5, 0.0)) {
        causes.push_back({mistake::negated_reflect, shares(global_behind_mirror)});
    }
    if (!direct_hits && lower(caustic_near_focus, 0.5))
        causes.push_back({mistake::snell_refraction,
                          shares(caustic_near_focus) + "; the caustic is spread, not focused"});
    if (causes.empty() && lower(global_far, 0.85))
        causes.push_back({mistake::distance_cap, shares(global_far)});
}

} // namespace

check_report check_photons(const scene_description& description, const std::vector<dvec3>& caustic_points,
                           const std::vector<dvec3>& global_points, const check_options& options) {
    check_report report;
    const std::vector<surface> surfaces = surfaces_of(description);
    const scene_type scene = make_scene<scene_type>(description);
    if (scene.lights().empty())
        throw parse_error({description.file, 0, 0}, "the scene has no light: no photon can exist");
    std::string& out = report.text;

    // ---- 1. every photon on a surface ---------------------------------------------------------
    const placed caustic = place(surfaces, caustic_points);
    const placed global = place(surfaces, global_points);

    // ---- the reference: the library's spec run --------------------------------------------------
    photon_tracer<scene_type, spec_bundle> tracer(scene, {.seed = options.seed, .max_bounce = options.max_bounce});
    const std::size_t n_caustic = std::max(caustic_points.size(), options.reference_size);
    const std::size_t n_global = std::max(global_points.size(), options.reference_size);
    const auto caustic_run = tracer.shoot_caustic(n_caustic);
    const auto global_run = tracer.shoot_global(n_global);
    const auto positions = [](const auto& photons) {
        std::vector<dvec3> v;
        v.reserve(photons.size());
        for (const auto& p : photons) v.push_back(p.position());
        return v;
    };
    const placed caustic_ref = place(surfaces, positions(caustic_run.photons));
    const placed global_ref = place(surfaces, positions(global_run.photons));

    out += format("photon-check: scene %s, %zu surfaces, %zu light(s)\n", description.file.c_str(),
                  surfaces.size(), scene.lights().size());
    out += format("reference: the library's spec run, seed %llu: %zu caustic, %zu global photons\n",
                  static_cast<unsigned long long>(options.seed), caustic_ref.points.size(),
                  global_ref.points.size());
    out += format("tolerance: a photon x is on a surface when its distance to it is at most "
                  "1e-5 * max(1, |x|_inf), decided exactly (CGAL Epeck)\n\n");

    // ---- counts per surface -------------------------------------------------------------------
    const auto fill = [&](kind_counts& k, const placed& file, const placed& ref) {
        k.photons = file.points.size();
        k.per_surface.assign(surfaces.size(), 0);
        k.reference_photons = ref.points.size();
        k.reference_per_surface.assign(surfaces.size(), 0);
        for (std::size_t s : file.surface) {
            if (s == no_surface) ++k.off_surface;
            else ++k.per_surface[s];
        }
        for (std::size_t s : ref.surface)
            if (s != no_surface) ++k.reference_per_surface[s];
    };
    fill(report.caustic, caustic, caustic_ref);
    fill(report.global, global, global_ref);
    out += format("%-14s %-7s %21s %21s\n", "surface", "kind", options.caustic_label.c_str(),
                  options.global_label.c_str());
    out += format("%-14s %-7s %10s %10s %10s %10s\n", "", "", "file", "reference", "file", "reference");
    const auto share = [](std::size_t x, std::size_t n) { return n ? 100.0 * double(x) / double(n) : 0.0; };
    for (std::size_t s = 0; s < surfaces.size(); ++s)
        out += format("%-14s %-7s %9.2f%% %9.2f%% %9.2f%% %9.2f%%\n", surfaces[s].name.c_str(),
                      surfaces[s].is_plane() ? "plane" : "sphere",
                      share(report.caustic.per_surface[s], report.caustic.photons),
                      share(report.caustic.reference_per_surface[s], report.caustic.reference_photons),
                      share(report.global.per_surface[s], report.global.photons),
                      share(report.global.reference_per_surface[s], report.global.reference_photons));
    out += format("%-14s %-7s %10zu %10zu %10zu %10zu\n", "photons", "", report.caustic.photons,
                  report.caustic.reference_photons, report.global.photons, report.global.reference_photons);
    out += format("%-14s %-7s %10zu %10s %10zu\n\n", "off surface", "", report.caustic.off_surface, "",
                  report.global.off_surface);

    const auto list_off = [&](const placed& p, const std::string& label) {
        std::size_t listed = 0;
        for (std::size_t i = 0; i < p.points.size() && listed < 5; ++i) {
            if (p.surface[i] != no_surface) continue;
            double nearest = std::numeric_limits<double>::infinity();
            std::size_t which = 0;
            for (std::size_t s = 0; s < surfaces.size(); ++s)
                if (surfaces[s].distance(p.points[i]) < nearest) {
                    nearest = surfaces[s].distance(p.points[i]);
                    which = s;
                }
            out += format("  %s:%zu: (%.9g, %.9g, %.9g) is %.3g from the nearest surface '%s' "
                          "(tolerance %.3g)\n", label.c_str(), i + 1, p.points[i].x, p.points[i].y,
                          p.points[i].z, nearest, surfaces.empty() ? "" : surfaces[which].name.c_str(),
                          tolerance(p.points[i]));
            ++listed;
        }
    };
    if (report.caustic.off_surface + report.global.off_surface > 0) {
        out += "photons off every surface (the first few of each file):\n";
        list_off(caustic, options.caustic_label);
        list_off(global, options.global_label);
        out += "\n";
        if (report.caustic.off_surface)
            report.reasons.push_back(format("%zu of %zu caustic photons lie on no surface of the scene",
                                            report.caustic.off_surface, report.caustic.photons));
        if (report.global.off_surface)
            report.reasons.push_back(format("%zu of %zu global photons lie on no surface of the scene",
                                            report.global.off_surface, report.global.photons));
    }

    // ---- 2. the statistical tests ---------------------------------------------------------------
    struct pending {
        std::string name;
        test_outcome outcome;
    };
    std::vector<pending> tests;
    const auto light_distance = [&](const dvec3& x) {
        double d = std::numeric_limits<double>::infinity();
        for (const auto& l : scene.lights()) d = std::min(d, glm::length(x - l.location));
        return d;
    };
    focus caustic_focus;
    const auto kind_tests = [&](const char* kind, const placed& file, const placed& ref, bool with_focus) {
        if (ref.points.empty()) {
            if (!file.points.empty())
                report.reasons.push_back(format("the file has %zu %s photons, but the spec stores none in "
                                                "this scene", file.points.size(), kind));
            return;
        }
        if (file.points.empty()) {
            report.reasons.push_back(format("the file has no %s photons; the spec stores them in this scene", kind));
            return;
        }
        const auto ref_counts = per_surface(ref, surfaces.size());
        tests.push_back({format("%s photons per surface", kind), homogeneity(per_surface(file, surfaces.size()), ref_counts)});
        const auto mains = main_surfaces(ref_counts);
        std::vector<grid> grids;
        for (std::size_t s : mains) grids.push_back(grid::of(surfaces[s], on(ref, s)));
        std::string names;
        for (std::size_t s : mains) names += (names.empty() ? "" : ", ") + surfaces[s].name;
        tests.push_back({format("%s photons per cell (8x8 on %s)", kind, names.c_str()),
                         homogeneity(cell_counts(surfaces, mains, grids, file), cell_counts(surfaces, mains, grids, ref))});
        // Distance from the nearest light, in shells of the reference's quantiles, finer in the
        // far tail (infinite planes put spec photons thousands of units away).
        std::vector<double> ref_distances;
        for (const dvec3& x : ref.points) ref_distances.push_back(light_distance(x));
        std::sort(ref_distances.begin(), ref_distances.end());
        std::vector<double> shell_edges;
        for (double q : {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995, 0.998, 0.999})
            shell_edges.push_back(quantile(ref_distances, q));
        const auto shells = [&](const placed& p) {
            std::vector<double> counts(shell_edges.size() + 1, 0.0);
            for (std::size_t i = 0; i < p.points.size(); ++i)
                if (p.surface[i] != no_surface) counts[bin_of(shell_edges, light_distance(p.points[i]))] += 1.0;
            return counts;
        };
        tests.push_back({format("%s photons per distance shell from the lights", kind), homogeneity(shells(file), shells(ref))});
        if (with_focus && !mains.empty()) {
            const std::size_t top = static_cast<std::size_t>(
                std::max_element(ref_counts.begin(), ref_counts.end()) - ref_counts.begin());
            caustic_focus = focus_of(surfaces[top], top, on(file, top), on(ref, top));
            if (caustic_focus.valid)
                tests.push_back({format("%s centroid on %s", kind, surfaces[top].name.c_str()), caustic_focus.test});
        }
    };
    kind_tests("caustic", caustic, caustic_ref, true);
    kind_tests("global", global, global_ref, false);

    report.per_test_level = sidak(options.alpha, tests.size());
    out += format("tests (two-sample, family level %g, Sidak: each at %.3g):\n", options.alpha, report.per_test_level);
    for (const auto& t : tests) {
        test_line line{t.name, t.outcome, t.outcome.p < report.per_test_level};
        out += format("  %-52s chi2 %10.1f  dof %3.0f  p %-10.3g %s\n", t.name.c_str(), t.outcome.statistic,
                      t.outcome.dof, t.outcome.p, line.rejected ? "REJECTED" : "ok");
        if (line.rejected)
            report.reasons.push_back(format("%s: unlike the spec run (p = %.3g < %.3g)", t.name.c_str(),
                                            t.outcome.p, report.per_test_level));
        report.tests.push_back(std::move(line));
    }
    if (caustic_focus.valid) {
        const surface& s = surfaces[caustic_focus.surface];
        const dvec3 cf = to_world(s, caustic_focus.file.mean[0], caustic_focus.file.mean[1]);
        const dvec3 cr = to_world(s, caustic_focus.reference.mean[0], caustic_focus.reference.mean[1]);
        out += format("caustic centroid on %s (within the reference's central 98%% box): file (%.4g, %.4g, %.4g), "
                      "reference (%.4g, %.4g, %.4g), %.3g apart\n", s.name.c_str(), cf.x, cf.y, cf.z, cr.x, cr.y,
                      cr.z, glm::length(cf - cr));
    }
    out += "\n";

    // ---- 3. signatures of known mistakes --------------------------------------------------------
    double light_top = -std::numeric_limits<double>::infinity();
    for (const auto& l : scene.lights()) light_top = std::max(light_top, l.location.y);
    const auto is_plane = [&](const dvec3&, std::size_t s) { return surfaces[s].is_plane(); };
    const auto all = [](const dvec3&, std::size_t) { return true; };
    // Directly lit: the first thing a ray from some light toward x meets is x's surface at x.
    const auto direct = [&](const dvec3& x, std::size_t s) {
        for (const auto& l : scene.lights()) {
            const dvec3 to = x - l.location;
            const double distance = glm::length(to);
            if (!(distance > 0.0)) continue;
            const auto h = scene.closest_hit(ray_t(l.location, to / distance));
            if (h && h->surface == s && (surfaces[s].is_plane() || std::fabs(h->t - distance) <= 1e-3 * distance))
                return true;
        }
        return false;
    };
    // Behind a mirror: on the side of some plane with Ks > 0 that no light is on.
    std::vector<std::size_t> mirrors;
    for (std::size_t s = 0; s < surfaces.size(); ++s)
        if (surfaces[s].is_plane() && description.materials[surfaces[s].material].ks() > 0.0) mirrors.push_back(s);
    const auto behind_mirror = [&](const dvec3& x, std::size_t on_surface_index) {
        for (std::size_t m : mirrors) {
            if (m == on_surface_index) continue;
            const surface& p = surfaces[m];
            const double side = glm::dot(p.unit_normal, x - p.point);
            bool any_light_there = false;
            for (const auto& l : scene.lights())
                if (glm::dot(p.unit_normal, l.location - p.point) * side > 0.0) any_light_there = true;
            if (!any_light_there && std::fabs(side) > tolerance(x)) return true;
        }
        return false;
    };

    auto& fs = report.features;
    // The order is what name_causes() reads: see the feature_index constants.
    fs.push_back(proportion("caustic photons on planes at z > 0", caustic, caustic_ref, is_plane,
                            [](const dvec3& x, std::size_t) { return x.z > 0.0; }));
    fs.push_back(proportion("global photons on planes at z > 0", global, global_ref, is_plane,
                            [](const dvec3& x, std::size_t) { return x.z > 0.0; }));
    fs.push_back(proportion("global photons above the highest light", global, global_ref, all,
                            [&](const dvec3& x, std::size_t) { return x.y > light_top; }));
    fs.push_back(proportion("caustic photons lit directly by a light", caustic, caustic_ref, all, direct));
    fs.push_back(proportion("global photons behind a mirror plane (Ks > 0)", global, global_ref, all, behind_mirror));
    // Far: beyond the reference's 97.5% quantile of the distance from the lights.
    std::vector<double> global_distances;
    for (const dvec3& x : global_ref.points) global_distances.push_back(light_distance(x));
    std::sort(global_distances.begin(), global_distances.end());
    const double far = quantile(global_distances, 0.975);
    fs.push_back(proportion(format("global photons farther than %.4g from the lights", far), global, global_ref, all,
                            [&](const dvec3& x, std::size_t) { return light_distance(x) > far; }));
    if (caustic_focus.valid) {
        const surface& s = surfaces[caustic_focus.surface];
        const double c0 = caustic_focus.reference.mean[0], c1 = caustic_focus.reference.mean[1];
        const double r50 = caustic_focus.radius50;
        fs.push_back(proportion(format("caustic photons on %s within %.3g of the reference centroid", s.name.c_str(), r50),
                                caustic, caustic_ref,
                                [&](const dvec3&, std::size_t i) { return i == caustic_focus.surface; },
                                [&](const dvec3& x, std::size_t) {
                                    double a = 0.0, b = 0.0;
                                    s.coordinates(x, a, b);
                                    return std::hypot(a - c0, b - c1) <= r50;
                                }));
    }
    out += "diagnostics (file vs reference):\n";
    for (const auto& f : fs)
        out += format("  %-62s %8.4f%% %8.4f%%  z %7.1f\n", f.name.c_str(), 100.0 * f.file_share(),
                      100.0 * f.reference_share(), f.z);
    out += "\n";

    report.pass = report.reasons.empty();
    if (!report.pass) name_causes(report);
    if (report.pass) {
        out += "PASS\n";
    } else {
        out += "FAIL\n";
        for (const auto& r : report.reasons) out += "  - " + r + "\n";
        if (!report.causes.empty()) {
            out += "likely cause:\n";
            for (const auto& c : report.causes)
                out += std::string("  - ") + describe(c.what) + ": " + c.evidence + "\n";
        }
    }
    return report;
}

} // namespace photon::check
