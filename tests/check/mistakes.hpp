#pragma once
/// \file
/// Simulations of the mistakes seen in public implementations of the assignment (spec-notes, "Not
/// reproduced"), so that the tests can show photon-check names each one. Used only by tests/check.
/// - Snell's law where the spec changes the sign, and photons emitted downward only: refraction
///   and direction policies (`course_snell_refraction`, `downward_directions`);
/// - plane hits in front of the image plane (z > 0) ignored: a scene wrapper;
/// - a distance cap checked before the segment is added, caustic photons stuck at an opaque first
///   hit, a reflect() that returns the negated mirror direction: switches of `mistaken_tracer`, a
///   copy of the library's caustic/global loops over those policies and that scene, because the
///   tracer has no hook for them. With every mistake off it stores exactly what
///   `photon_tracer<Scene, spec_bundle>` stores (tested). Any set of mistakes combines:
///   `mistaken_run` (support.hpp) picks the policies and the scene from a `mistakes` value.
#include <simulated.hpp>

#include <photon/math/optics.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/trace/bundles.hpp>
#include <photon/trace/tracer.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace photon::test {

/// Snell's law with the spec's indices (eta = n1 / ior entering, n1 * ior leaving): the course's
/// ray-tracer formula `(n1/n2)(u - (u.N)N) - cos_theta2 N` used for photons, without the sign
/// change the assignment asks for. Written out here rather than taken from the library.
struct course_snell_refraction {
    double n_outside = course_outside_index;

    [[nodiscard]] std::optional<dvec3> transmit(const dvec3& u, const dvec3& normal, double ior) const noexcept {
        const bool entering = glm::dot(u, normal) < 0.0;
        const dvec3 n = entering ? normal : -normal;
        const double eta = entering ? n_outside / ior : n_outside * ior;
        const double u_dot_n = glm::dot(u, n);
        const double radicand = 1.0 - eta * eta * (1.0 - u_dot_n * u_dot_n);
        if (radicand < 0.0) return std::nullopt;
        return glm::normalize(eta * (u - u_dot_n * n) - std::sqrt(radicand) * n);
    }
};
static_assert(refraction_policy<course_snell_refraction>);

/// The spec directions, but every emitted photon forced downward (y = -|y|), as an implementation
/// that "fixed" the hemisphere routine toward the floor would; and a scene whose planes are
/// invisible where z > 0 (an implementation that rejected such hits). photon-check simulates
/// both itself, to explain them away (tools/photon-check/simulated.hpp): the same types.
using downward_directions = check::downward_emission;
template <class Scene>
using front_blind_scene = check::front_blind<Scene>;

/// Which mistakes to make (any combination).
struct mistakes {
    bool snell_refraction = false;         ///< course_snell_refraction instead of spec_refraction
    bool downward_emission = false;        ///< downward_directions instead of spec_directions
    bool front_plane_hits_ignored = false; ///< front_blind_scene over the scene
    /// Store a caustic photon at an opaque first hit instead of discarding it.
    bool opaque_first_hit_sticks = false;
    /// Reflect to `-(u - 2 (u.n) n)` instead of `u - 2 (u.n) n` (mirror bounces and TIR).
    bool negated_reflect = false;
    /// Discard a photon once the distance it has travelled exceeds this, testing before the
    /// segment to the current hit is added (so the last segment is never capped).
    double distance_cap_before_segment = std::numeric_limits<double>::infinity();
};

/// The library's spec tracer (glibc rand, spec flux) over Scene with the given refraction and
/// direction policies, and the switches of `mistakes` that have no policy.
template <class Scene, class Refraction = spec_refraction, class Directions = spec_directions>
class mistaken_tracer {
public:
    using bundle = spec_bundle;
    using rng_type = bundle::rng;

    mistaken_tracer(const Scene& s, mistakes m, std::uint64_t seed, int max_bounce = 5)
        : scene_(&s), m_(m), rng_(seed), max_bounce_(max_bounce) {}

    /// Stores n photons of a kind (lights share n equally, as the spec does); positions only.
    std::vector<dvec3> shoot(photon_kind kind, std::size_t n) {
        std::vector<dvec3> out;
        const auto& lights = scene_->lights();
        const std::vector<std::size_t> shares = flux_.shares(lights, n);
        for (std::size_t k = 0; k < lights.size(); ++k) {
            std::size_t stored = 0;
            for (std::uint64_t emitted = 0; stored < shares[k] && emitted < 1000 * (shares[k] + 1); ++emitted) {
                photon_t p(lights[k].location, directions_.emit(rng_));
                const bool ok = kind == photon_kind::caustic ? caustic(p) : global(p);
                if (ok) {
                    out.push_back(p.position());
                    ++stored;
                }
            }
        }
        return out;
    }

private:
    dvec3 mirror(const dvec3& u, const dvec3& n) const {
        const dvec3 r = reflect(u, n);
        return m_.negated_reflect ? -r : r;
    }
    /// The capped implementation's test at the top of each bounce, before adding the segment.
    bool over_cap(double travelled) const {
        return travelled > m_.distance_cap_before_segment;
    }

    bool caustic(photon_t& p) {
        double travelled = 0.0;
        for (int bounce = 0;; ++bounce) {
            if (bounce > max_bounce_ || over_cap(travelled)) return false;
            const auto h = scene_->closest_hit(p);
            if (!h) return false;
            travelled += h->t;
            const material& mat = scene_->material_at(*h);
            if (mat.transmissive()) {
                const dvec3 u = p.direction();
                const auto t = refraction_.transmit(u, h->normal, mat.ior);
                const dvec3 w = t ? *t : mirror(u, h->normal);
                p.reset(spawn_origin(*h, w), w);
                continue;
            }
            if (bounce == 0 && !m_.opaque_first_hit_sticks) return false;
            p.stick(h->point, h->surface);
            return true;
        }
    }

    bool global(photon_t& p) {
        double travelled = 0.0;
        for (int bounce = 0;; ++bounce) {
            if (bounce > max_bounce_ || over_cap(travelled)) return false;
            const auto h = scene_->closest_hit(p);
            if (!h) return false;
            travelled += h->t;
            const material& mat = scene_->material_at(*h);
            const double roulette = genrand(rng_, 0.0, 1.0);
            const dvec3 u = p.direction();
            dvec3 w;
            if (roulette < mat.kd()) w = directions_.diffuse(rng_, h->normal, u);
            else if (roulette < mat.kd() + mat.ks()) w = mirror(u, h->normal);
            else {
                p.stick(h->point, h->surface);
                return true;
            }
            p.reset(spawn_origin(*h, w), w);
        }
    }

    const Scene* scene_;
    mistakes m_;
    rng_type rng_;
    int max_bounce_;
    Directions directions_{};
    Refraction refraction_{};
    bundle::flux flux_{};
};

} // namespace photon::test
