// photon-check's judgement: the reference run, the tests, and the result they add up to. See
// check.hpp for what is decided how; diagnosis.cpp names the mistakes, report.cpp writes the result.
#include "check.hpp"
#include "simulated.hpp"

#include <photon/core/parse_error.hpp>
#include <photon/scene/build.hpp>
#include <photon/stats/two_sample.hpp>
#include <photon/trace/tracer.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>

namespace photon::check {

std::string invalid_option(const check_options& o) {
    if (!(o.alpha > 0.0 && o.alpha <= 0.5)) return "--alpha must be in (0, 0.5], got " + std::to_string(o.alpha);
    if (o.max_bounce < 0 || o.max_bounce > 1000)
        return "--max-bounce must be in [0, 1000], got " + std::to_string(o.max_bounce);
    if (o.reference_size < 1) return "--reference must be at least 1";
    return {};
}

namespace {

/// The grid: 8 bins of the first coordinate, then 8 of the second within each (equal reference counts).
constexpr int grid_bins = 8;
/// Photons off every surface listed in the report, per file.
constexpr std::size_t listed_off_surface = 5;

std::string format(const char* pattern, auto... values) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, pattern, values...);
    return buffer;
}

std::vector<double> per_surface(const placed_photons& p, std::size_t surfaces) {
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
    [[nodiscard]] std::size_t cell(const surface& s, const dvec3& x) const {
        double a = 0.0, b = 0.0;
        s.coordinates(x, a, b);
        const std::size_t i = bin_of(a_edges, a);
        return i * grid_bins + bin_of(b_edges[i], b);
    }
};

std::vector<dvec3> on(const placed_photons& p, std::size_t s) {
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
                                const std::vector<grid>& grids, const placed_photons& p) {
    std::vector<double> counts(mains.size() * grid_bins * grid_bins, 0.0);
    for (std::size_t i = 0; i < p.points.size(); ++i) {
        const auto it = std::find(mains.begin(), mains.end(), p.surface[i]);
        if (it == mains.end()) continue;
        const auto m = static_cast<std::size_t>(it - mains.begin());
        counts[m * grid_bins * grid_bins + grids[m].cell(surfaces[p.surface[i]], p.points[i])] += 1.0;
    }
    return counts;
}

dvec3 to_world(const surface& s, double a, double b) { return s.point + a * s.u_axis + b * s.v_axis; }

/// The caustic focus on a plane: the centroids within the reference's central 98% box, their test,
/// and the disc of the reference's median radius about its centroid.
struct focus_test {
    stats::chi_square_result test;
    centroids where;
    focus_disc disc;
};

std::optional<focus_test> focus_of(const surface& s, std::size_t index, const std::vector<dvec3>& file_points,
                                   const std::vector<dvec3>& reference_points) {
    if (!s.is_plane() || reference_points.size() < 100 || file_points.size() < 2) return std::nullopt;
    std::vector<double> a, b;
    for (const dvec3& x : reference_points) {
        double u = 0.0, v = 0.0;
        s.coordinates(x, u, v);
        a.push_back(u);
        b.push_back(v);
    }
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    const double box[2][2] = {{quantile(a, 0.01), quantile(a, 0.99)}, {quantile(b, 0.01), quantile(b, 0.99)}};
    const auto windowed = [&](const std::vector<dvec3>& points) {
        std::vector<double> u, v;
        for (const dvec3& x : points) {
            double p = 0.0, q = 0.0;
            s.coordinates(x, p, q);
            if (p >= box[0][0] && p <= box[0][1] && q >= box[1][0] && q <= box[1][1]) {
                u.push_back(p);
                v.push_back(q);
            }
        }
        return std::pair{u, v};
    };
    const auto [fu, fv] = windowed(file_points);
    const auto [ru, rv] = windowed(reference_points);
    if (fu.size() < 2) return std::nullopt;
    const stats::moments_2d file = stats::moments(fu, fv), reference = stats::moments(ru, rv);
    focus_test out;
    out.test = stats::equal_means(file, reference);
    out.where = {s.name, to_world(s, file.mean[0], file.mean[1]), to_world(s, reference.mean[0], reference.mean[1])};
    std::vector<double> radii;
    for (std::size_t i = 0; i < ru.size(); ++i) radii.push_back(std::hypot(ru[i] - reference.mean[0], rv[i] - reference.mean[1]));
    std::sort(radii.begin(), radii.end());
    out.disc = {index, {reference.mean[0], reference.mean[1]}, quantile(radii, 0.5)};
    return out;
}

kind_counts count_kind(const std::vector<surface>& surfaces, const placed_photons& file, const placed_photons& ref) {
    kind_counts k;
    k.photons = file.points.size();
    k.per_surface.assign(surfaces.size(), 0);
    k.reference_photons = ref.points.size();
    k.reference_per_surface.assign(surfaces.size(), 0);
    for (std::size_t i = 0; i < file.points.size(); ++i) {
        const std::size_t s = file.surface[i];
        if (s != no_surface) {
            ++k.per_surface[s];
            continue;
        }
        if (k.off_surface++ >= listed_off_surface) continue;
        off_surface_photon off;
        off.line = i + 1;
        off.position = file.points[i];
        off.distance = std::numeric_limits<double>::infinity();
        for (const surface& candidate : surfaces)
            if (candidate.distance(off.position) < off.distance) {
                off.distance = candidate.distance(off.position);
                off.nearest = candidate.name;
            }
        off.tolerance = tolerance(off.position);
        k.first_off.push_back(std::move(off));
    }
    for (std::size_t s : ref.surface)
        if (s != no_surface) ++k.reference_per_surface[s];
    return k;
}

/// The tests of one kind (step 3), and the caustic focus when asked for.
struct kind_tests {
    std::vector<test_line> tests;
    std::optional<focus_test> focus;
    std::vector<std::string> reasons; ///< a kind missing from the files or from the spec
};

kind_tests test_kind(const char* kind, const std::vector<surface>& surfaces, const traced_scene& scene,
                     const placed_photons& file, const placed_photons& ref, bool with_focus) {
    kind_tests out;
    if (ref.points.empty()) {
        if (!file.points.empty())
            out.reasons.push_back(format("the file has %zu %s photons, but the spec stores none in this scene",
                                         file.points.size(), kind));
        return out;
    }
    if (file.points.empty()) {
        out.reasons.push_back(format("the file has no %s photons; the spec stores them in this scene", kind));
        return out;
    }
    const auto add = [&](std::string name, stats::chi_square_result r) { out.tests.push_back({std::move(name), r, false}); };
    const auto ref_counts = per_surface(ref, surfaces.size());
    add(format("%s photons per surface", kind), stats::homogeneity(per_surface(file, surfaces.size()), ref_counts));
    const auto mains = main_surfaces(ref_counts);
    std::vector<grid> grids;
    for (std::size_t s : mains) grids.push_back(grid::of(surfaces[s], on(ref, s)));
    std::string names;
    for (std::size_t s : mains) names += (names.empty() ? "" : ", ") + surfaces[s].name;
    add(format("%s photons per cell (8x8 on %s)", kind, names.c_str()),
        stats::homogeneity(cell_counts(surfaces, mains, grids, file), cell_counts(surfaces, mains, grids, ref)));
    // Distance from the nearest light, in shells of the reference's quantiles, finer in the far
    // tail (infinite planes put spec photons thousands of units away).
    const auto light_distance = [&](const dvec3& x) {
        double d = std::numeric_limits<double>::infinity();
        for (const auto& l : scene.lights()) d = std::min(d, glm::length(x - l.location));
        return d;
    };
    std::vector<double> ref_distances;
    for (const dvec3& x : ref.points) ref_distances.push_back(light_distance(x));
    std::sort(ref_distances.begin(), ref_distances.end());
    std::vector<double> shell_edges;
    for (double q : {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995, 0.998, 0.999})
        shell_edges.push_back(quantile(ref_distances, q));
    const auto shells = [&](const placed_photons& p) {
        std::vector<double> counts(shell_edges.size() + 1, 0.0);
        for (std::size_t i = 0; i < p.points.size(); ++i)
            if (p.surface[i] != no_surface) counts[bin_of(shell_edges, light_distance(p.points[i]))] += 1.0;
        return counts;
    };
    add(format("%s photons per distance shell from the lights", kind), stats::homogeneity(shells(file), shells(ref)));
    if (with_focus && !mains.empty()) {
        const auto top = static_cast<std::size_t>(std::max_element(ref_counts.begin(), ref_counts.end()) - ref_counts.begin());
        out.focus = focus_of(surfaces[top], top, on(file, top), on(ref, top));
        if (out.focus) add(format("%s centroid on %s", kind, surfaces[top].name.c_str()), out.focus->test);
    }
    return out;
}

std::vector<dvec3> positions(const auto& photons) {
    std::vector<dvec3> v;
    v.reserve(photons.size());
    for (const auto& p : photons) v.push_back(p.position());
    return v;
}

/// The reference over Scene with Bundle, caustic pass first as the spec; `negated`: with
/// negated_reflect_events around both spec rules.
template <class Bundle, class Scene>
reference_photons trace_reference(const Scene& scene, const std::vector<surface>& surfaces, const check_options& options,
                                  std::size_t caustic_count, std::size_t global_count, bool negated) {
    photon_tracer<Scene, Bundle> tracer(scene, {.seed = options.seed, .max_bounce = options.max_bounce});
    const std::size_t nc = std::max(caustic_count, options.reference_size);
    const std::size_t ng = std::max(global_count, options.reference_size);
    reference_photons out;
    if (negated) {
        using caustic_rule = decltype(tracer.caustic_policy());
        using global_rule = decltype(tracer.global_policy());
        out.caustic = place_photons(
            surfaces, positions(tracer.shoot_with(photon_kind::caustic, nc,
                                                  negated_reflect_events<caustic_rule>{tracer.caustic_policy()}).photons));
        out.global = place_photons(
            surfaces, positions(tracer.shoot_with(photon_kind::global, ng,
                                                  negated_reflect_events<global_rule>{tracer.global_policy()}).photons));
        return out;
    }
    out.caustic = place_photons(surfaces, positions(tracer.shoot_caustic(nc).photons));
    out.global = place_photons(surfaces, positions(tracer.shoot_global(ng).photons));
    return out;
}

template <class Scene>
reference_photons trace_reference_over(const Scene& scene, const std::vector<surface>& surfaces,
                                       const check_options& options, std::size_t caustic_count,
                                       std::size_t global_count, bool downward, bool negated) {
    if (downward)
        return trace_reference<spec_bundle::with_directions<downward_emission>>(scene, surfaces, options, caustic_count,
                                                                                global_count, negated);
    return trace_reference<spec_bundle>(scene, surfaces, options, caustic_count, global_count, negated);
}

} // namespace

reference_photons run_reference(const scene_description& description, const check_options& options,
                                std::size_t caustic_count, std::size_t global_count,
                                const std::vector<mistake>& simulate) {
    const std::vector<surface> surfaces = surfaces_of(description);
    const traced_scene scene = make_scene<traced_scene>(description);
    if (scene.lights().empty())
        throw parse_error({description.file, 0, 0}, "the scene has no light: no photon can exist");
    const auto makes = [&](mistake m) { return std::find(simulate.begin(), simulate.end(), m) != simulate.end(); };
    const bool downward = makes(mistake::downward_emission), negated = makes(mistake::negated_reflect);
    if (makes(mistake::front_plane_hits_ignored))
        return trace_reference_over(front_blind<traced_scene>(scene), surfaces, options, caustic_count, global_count,
                                    downward, negated);
    return trace_reference_over(scene, surfaces, options, caustic_count, global_count, downward, negated);
}

check_result check_photons(const scene_description& description, const std::vector<dvec3>& caustic,
                           const std::vector<dvec3>& global, const check_options& options) {
    return check_photons(description, run_reference(description, options, caustic.size(), global.size()), caustic,
                         global, options);
}

check_result check_photons(const scene_description& description, const reference_photons& reference,
                           const std::vector<dvec3>& caustic_points, const std::vector<dvec3>& global_points,
                           const check_options& options) {
    const std::vector<surface> surfaces = surfaces_of(description);
    const traced_scene scene = make_scene<traced_scene>(description);
    if (scene.lights().empty())
        throw parse_error({description.file, 0, 0}, "the scene has no light: no photon can exist");
    check_result r;
    r.scene_file = description.file;
    for (const surface& s : surfaces) r.surfaces.push_back({s.name, s.is_plane()});
    r.lights = scene.lights().size();
    r.options = options;

    // 1. every photon on a surface
    const placed_photons caustic = place_photons(surfaces, caustic_points);
    const placed_photons global = place_photons(surfaces, global_points);
    r.caustic = count_kind(surfaces, caustic, reference.caustic);
    r.global = count_kind(surfaces, global, reference.global);
    if (r.caustic.off_surface)
        r.reasons.push_back(format("%zu of %zu caustic photons lie on no surface of the scene", r.caustic.off_surface,
                                   r.caustic.photons));
    if (r.global.off_surface)
        r.reasons.push_back(format("%zu of %zu global photons lie on no surface of the scene", r.global.off_surface,
                                   r.global.photons));

    // 3. the statistical tests, as one family
    kind_tests caustic_tests = test_kind("caustic", surfaces, scene, caustic, reference.caustic, true);
    kind_tests global_tests = test_kind("global", surfaces, scene, global, reference.global, false);
    for (kind_tests* k : {&caustic_tests, &global_tests}) {
        r.reasons.insert(r.reasons.end(), k->reasons.begin(), k->reasons.end());
        r.tests.insert(r.tests.end(), k->tests.begin(), k->tests.end());
    }
    r.per_test_level = stats::sidak_alpha(options.alpha, r.tests.size());
    for (test_line& t : r.tests) {
        t.rejected = t.outcome.p_value < r.per_test_level;
        if (t.rejected)
            r.reasons.push_back(format("%s: unlike the spec run (p = %.3g < %.3g)", t.name.c_str(), t.outcome.p_value,
                                       r.per_test_level));
    }
    if (caustic_tests.focus) r.focus = caustic_tests.focus->where;

    // 4. the diagnosis
    std::optional<focus_disc> disc;
    if (caustic_tests.focus) disc = caustic_tests.focus->disc;
    r.features = measure_features({description, surfaces, scene, caustic, global, reference.caustic, reference.global, disc});
    r.pass = r.reasons.empty();
    if (r.pass) return r;
    r.causes = diagnose(r.features);
    // Explain away, in two tiers. The signatures of downward emission and of z > 0 hits ignored
    // hold whatever else is wrong (their populations are chosen so), so once named they are made
    // by the reference too and the others are looked for against it; negated reflect's (behind a
    // mirror) depends on how many photons reach the mirror, which those two change, so it is made
    // by the reference only once it is named against a reference that makes them.
    const auto round = [&](const std::vector<mistake>& given) {
        const reference_photons made =
            run_reference(description, options, caustic_points.size(), global_points.size(), given);
        r.features_given_simulated =
            measure_features({description, surfaces, scene, caustic, global, made.caustic, made.global, disc});
        return diagnose(*r.features_given_simulated, given);
    };
    std::vector<likely_cause> kept, found = r.causes;
    for (const auto& tier : {std::vector<mistake>{mistake::downward_emission, mistake::front_plane_hits_ignored},
                             std::vector<mistake>{mistake::negated_reflect}}) {
        bool grew = false;
        for (const likely_cause& c : found)
            if (std::find(tier.begin(), tier.end(), c.what) != tier.end()) {
                kept.push_back(c);
                r.simulated.push_back(c.what);
                grew = true;
            }
        if (grew) found = round(r.simulated);
    }
    r.causes = kept;
    r.causes.insert(r.causes.end(), found.begin(), found.end());
    std::sort(r.causes.begin(), r.causes.end(),
              [](const likely_cause& a, const likely_cause& b) { return a.what < b.what; });
    return r;
}

} // namespace photon::check
