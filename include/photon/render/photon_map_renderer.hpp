#pragma once
/// \file
/// `photon_map_renderer<Scene, Bsdf>`: an image from Jensen's two photon maps (Jensen 2001, ch. 9;
/// rendering-notes, "An image from the maps"). A camera ray is followed through mirror and
/// dielectric events (sampled by the BSDF, `transport_mode::radiance`, up to `max_depth` events)
/// to each surface with a diffuse lobe, and there
///   L(x, w_o) = L_direct + L_caustic + L_indirect
/// - L_direct: a shadow ray to each point light, sum_l f I_l |cos theta_l| / d_l^2, I_l = Phi_l / 4 pi;
/// - L_caustic: the caustic map's radiance estimate at x (L S+ D photons);
/// - L_indirect: final gathering: `gather_rays` cosine-weighted rays about the normal on w_o's side;
///   each is followed through specular events to a diffuse surface y where the global map's
///   radiance estimate toward the ray is read; with f cos / pdf = (1 - alpha) rho_d, L_indirect =
///   (1 - alpha) rho_d mean(L_global(y)). `gather_rays = 0` is the preview: the estimate at x itself
///   of the global map without its direct (bounce 0) and caustic photons, which the two terms
///   above already count.
/// A surface with diffuse and specular lobes adds both: the diffuse terms with the diffuse part's
/// f, and the specular part by sampling only the non-diffuse lobes (weight scaled by their total
/// probability). A ray that meets nothing carries 0 (no environment light).
/// Conventions: w_o points from x toward the viewer; normals are the shapes' own (the BSDF finds
/// the side); every pixel is rendered by `render_pixels` (pixel_loop.hpp) from its own keyed stream,
/// and the maps from keyed photon streams (trace/jensen.hpp), so an image's bits do not depend on
/// the thread count.
#include <photon/map/filters.hpp>
#include <photon/map/photon_map.hpp>
#include <photon/map/radiance_estimate.hpp>
#include <photon/math/ray.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/render/film.hpp>
#include <photon/render/pixel_loop.hpp>
#include <photon/render/render_options.hpp>
#include <photon/scene/hit.hpp>
#include <photon/scene/traceable_scene.hpp>
#include <photon/trace/bsdf.hpp>
#include <photon/trace/bsdf_policy.hpp>
#include <photon/trace/jensen.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace photon {

/// The density filter of the radiance estimates (map/filters.hpp).
enum class filter_kind { box, cone, simpson };

/// The filter named `name` ("box", "cone", "simpson"), or nothing.
[[nodiscard]] inline std::optional<filter_kind> parse_filter(const std::string& name) {
    if (name == "box") return filter_kind::box;
    if (name == "cone") return filter_kind::cone;
    if (name == "simpson") return filter_kind::simpson;
    return std::nullopt;
}

/// Settings of the photon-map method (besides the shared `render_options`).
struct photon_map_options {
    std::size_t caustic_photons = 200'000; ///< caustic map deposits (0: no caustic term)
    std::size_t global_photons = 200'000;  ///< global map deposits
    std::size_t k = 100;                   ///< deposits each estimate gathers
    double max_radius = 0.5;               ///< r_max: the estimates' radius cap (scene units)
    filter_kind filter = filter_kind::cone; ///< the estimates' filter (cone: Jensen's, k_c = 1.1)
    int gather_rays = 32;                  ///< final-gathering rays at a first diffuse hit; 0: preview
    int max_depth = 8;                     ///< specular events followed from the camera (and a gather ray)
    int max_bounce = 50;                   ///< photon paths end after this many events
    bool direct = true;                    ///< add the shadow-ray term
    bool caustics = true;                  ///< add the caustic map's term
    bool indirect = true;                  ///< add the gathered (or preview) term
};

/// The first bad photon-map option, named as photon-render spells it, or nothing.
[[nodiscard]] inline std::optional<std::string> check(const photon_map_options& o) {
    if (o.k < 1) return "--k: must be at least 1";
    if (!(o.max_radius > 0.0)) return "--max-radius: must be > 0";
    if (o.gather_rays < 0) return "--gather: must be >= 0";
    if (o.max_depth < 0) return "--depth: must be >= 0";
    if (o.max_bounce < 0) return "--max-bounce: must be >= 0";
    if (o.indirect && o.global_photons == 0) return "--global: must be >= 1 (the indirect term reads the global map)";
    return std::nullopt;
}

/// The maps a render reads: caustic, global, and the global map without direct and caustic
/// deposits (the preview's), with the passes' counts.
struct render_maps {
    photon_map caustic;  ///< L S+ D
    photon_map global;   ///< every deposit
    photon_map indirect; ///< global deposits that are neither direct nor caustic (preview only)
    pass_stats caustic_stats; ///< the caustic pass's counts
    pass_stats global_stats;  ///< the global pass's counts
};

/// Shoots and builds the maps for `options` (photons on `shared.threads`, seed `shared.seed`).
template <traceable_scene Scene, class Bsdf = course_bsdf>
[[nodiscard]] render_maps build_render_maps(const Scene& scene, const photon_map_options& options,
                                            const render_options& shared, Bsdf bsdf = {}) {
    const jensen_tracer<Scene, Bsdf> tracer(
        scene, {.seed = shared.seed, .max_bounce = options.max_bounce, .threads = shared.threads, .sharing = shared.sharing},
        bsdf);
    jensen_result caustic = tracer.shoot_caustic(options.caustics ? options.caustic_photons : 0);
    jensen_result global = tracer.shoot_global(options.indirect ? options.global_photons : 0);
    render_maps out;
    out.caustic_stats = caustic.stats;
    out.global_stats = global.stats;
    if (options.indirect && options.gather_rays == 0) {
        std::vector<deposit> rest;
        for (const deposit& d : global.deposits)
            if (!d.direct() && !d.caustic()) rest.push_back(d);
        out.indirect = photon_map(std::move(rest));
    }
    out.caustic = photon_map(std::move(caustic.deposits));
    out.global = photon_map(std::move(global.deposits));
    return out;
}

/// Renders a scene from its photon maps (see the file comment).
template <traceable_scene Scene, class Bsdf = course_bsdf>
class photon_map_renderer {
    static_assert(bsdf_policy<Bsdf>, "photon::photon_map_renderer: Bsdf must satisfy photon::bsdf_policy");
    // The specular continuation samples only the non-diffuse lobes, so it needs their probability.
    static_assert(requires(const material& m) {
        { Bsdf::probabilities(m) } -> std::same_as<lobe_probabilities>;
    }, "photon::photon_map_renderer: Bsdf must give its lobe probabilities (Bsdf::probabilities, as photon::course_bsdf does)");

public:
    /// A renderer over `scene` and `maps` (both must outlive it).
    photon_map_renderer(const Scene& scene, const render_maps& maps, photon_map_options options = {}, Bsdf bsdf = {})
        : scene_(&scene), maps_(&maps), options_(options), bsdf_(std::move(bsdf)) {}

    /// The film of camera `c` (its size replaced by `shared`'s width/height when set).
    [[nodiscard]] film render(const camera& c, const render_options& shared) const {
        const camera view = film_camera(c, shared);
        return render_pixels(view, shared, [this] {
            return [this, state = estimators(options_)](const ray_t& r, pcg32& rng) mutable {
                return radiance(r, rng, state);
            };
        });
    }

    /// The radiance along camera ray r, drawing from rng (per-thread estimator state in `state`).
    struct estimator_state;
    [[nodiscard]] dvec3 radiance(const ray_t& r, pcg32& rng, estimator_state& state) const {
        return trace(r, rng, state, /*gathering=*/false);
    }

    /// One estimator for each filter kind: a thread's buffers.
    struct estimator_state {
        std::variant<radiance_estimator<box_filter>, radiance_estimator<cone_filter>,
                     radiance_estimator<simpson_filter>>
            estimator;
    };
    /// A thread's estimator state for `o` (k, r_max, filter).
    [[nodiscard]] static estimator_state estimators(const photon_map_options& o) {
        const estimate_options e{.k = o.k, .max_radius = o.max_radius};
        switch (o.filter) {
        case filter_kind::box: return {radiance_estimator<box_filter>(e)};
        case filter_kind::simpson: return {radiance_estimator<simpson_filter>(e)};
        case filter_kind::cone: break;
        }
        return {radiance_estimator<cone_filter>(e)};
    }

    /// The settings.
    [[nodiscard]] const photon_map_options& options() const noexcept { return options_; }

private:
    /// Follows r through specular events; at each diffuse lobe adds the camera-side terms
    /// (`gathering` false) or the global map's estimate (a final-gathering ray, `gathering` true).
    dvec3 trace(ray_t r, pcg32& rng, estimator_state& state, bool gathering) const {
        dvec3 throughput(1.0), sum(0.0);
        for (int depth = 0;; ++depth) {
            const auto h = scene_->closest_hit(r);
            if (!h) return sum;
            const material& m = scene_->material_at(*h);
            const dvec3 x(h->point), n(h->normal);
            const dvec3 wo = -dvec3(r.direction());
            const lobe_probabilities p = Bsdf::probabilities(m);
            if (p.diffuse > 0.0) {
                const auto f = [&](const dvec3& wi, const dvec3& w) { return bsdf_.f(m, w, wi, n); };
                dvec3 l(0.0);
                if (gathering) {
                    l = estimate(state, maps_->global, x, wo, f);
                } else {
                    if (options_.direct) l += direct(*h, x, n, wo, m);
                    if (options_.caustics && !maps_->caustic.empty()) l += estimate(state, maps_->caustic, x, wo, f);
                    if (options_.indirect) l += indirect(*h, n, wo, m, rng, state);
                }
                sum += throughput * l;
            }
            // The specular part: sample only the non-diffuse lobes (u_lobe in [P_d, 1)).
            const double rest = 1.0 - p.diffuse;
            if (!(rest > 0.0) || depth >= options_.max_depth) return sum;
            const double u = p.diffuse + rng.uniform() * rest;
            const glm::dvec2 u_dir(rng.uniform(), rng.uniform());
            const std::optional<bsdf_sample> s = bsdf_.sample(m, wo, n, std::min(u, std::nextafter(1.0, 0.0)),
                                                              u_dir, transport_mode::radiance);
            if (!s || !s->specular()) return sum; // absorbed (the lobes' leftover probability)
            // The sample's weight divides by its lobe's probability P_s; picking it here had P_s / rest.
            throughput *= s->weight * rest;
            if (!(mean(throughput) > 0.0)) return sum;
            r = ray_t(spawn_origin(*h, s->wi), s->wi);
        }
    }

    template <class F>
    dvec3 estimate(estimator_state& state, const photon_map& map, const dvec3& x, const dvec3& wo, const F& f) const {
        if (map.empty()) return dvec3(0.0);
        return std::visit([&](auto& e) { return e.radiance(map, x, wo, f); }, state.estimator);
    }

    /// Shadow rays: sum over lights of f I |cos| / d^2 where the light is visible.
    template <class Hit>
    dvec3 direct(const Hit& h, const dvec3& x, const dvec3& n, const dvec3& wo, const material& m) const {
        dvec3 sum(0.0);
        for (const light& l : scene_->lights()) {
            const dvec3 to = dvec3(l.location) - x;
            const double d2 = glm::dot(to, to);
            if (!(d2 > 0.0)) continue;
            const double d = std::sqrt(d2);
            const dvec3 wi = to / d;
            const dvec3 fv = bsdf_.f(m, wo, wi, n);
            if (!(mean(fv) > 0.0)) continue;
            const dvec3 origin = spawn_origin(h, wi);
            const auto blocker = scene_->closest_hit(ray_t(origin, wi));
            if (blocker && glm::length(dvec3(blocker->point) - origin) < glm::length(dvec3(l.location) - origin))
                continue;
            const dvec3 intensity = dvec3(l.emissivity) / (4.0 * std::numbers::pi); // I = Phi / 4 pi
            sum += fv * intensity * std::fabs(glm::dot(wi, n)) / d2;
        }
        return sum;
    }

    /// Final gathering (or the preview's estimate at x).
    template <class Hit>
    dvec3 indirect(const Hit& h, const dvec3& n, const dvec3& wo, const material& m, pcg32& rng,
                   estimator_state& state) const {
        const dvec3 x(h.point);
        if (options_.gather_rays == 0) {
            const auto f = [&](const dvec3& wi, const dvec3& w) { return bsdf_.f(m, w, wi, n); };
            return estimate(state, maps_->indirect, x, wo, f);
        }
        const dvec3 n_wo = glm::dot(wo, n) >= 0.0 ? n : -n;
        dvec3 sum(0.0);
        for (int g = 0; g < options_.gather_rays; ++g) {
            const glm::dvec2 u(rng.uniform(), rng.uniform());
            const dvec3 wi = course_bsdf::cosine_direction(u, n_wo);
            sum += trace(ray_t(spawn_origin(h, wi), wi), rng, state, /*gathering=*/true);
        }
        // f cos / pdf = ((1 - alpha) rho_d / pi) cos / (cos / pi) = (1 - alpha) rho_d.
        const dvec3 albedo = (1.0 - std::clamp(m.alpha, 0.0, 1.0)) * glm::max(m.diffuse, dvec3(0.0));
        return albedo * sum / double(options_.gather_rays);
    }

    const Scene* scene_;
    const render_maps* maps_;
    photon_map_options options_;
    Bsdf bsdf_;
};

} // namespace photon
