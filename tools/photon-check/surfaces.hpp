#pragma once
/// \file
/// The surfaces of a scene as its file writes them (a plane's point and normal as given, not
/// normalised; a sphere's centre and radius), and the question photon-check asks of every photon:
/// which surface is it on?
///
/// The tolerance. A point x is on a surface when its Euclidean distance to the surface is at most
/// `tolerance(x) = 1e-5 * max(1, |x|_inf)` (the double nearest that product). Why that value: a
/// file written with 6 significant digits (C's `%g`, the default of `std::ostream`, the most
/// common way photon files are written) moves each coordinate by at most 5e-6 |x|_inf, so the
/// point by at most sqrt(3) * 5e-6 |x|_inf = 8.7e-6 |x|_inf from where it was computed; `%f`
/// (6 decimals) moves it by at most 8.7e-7; floats in the tracer add ~1e-7 relative. All stay
/// under the tolerance, while a photon misplaced by a bug (an unprojected hit, a point a segment
/// too far, a photon moved by 1e-4 of the scene's size) is not.
///
/// The decision is exact: `on_surface` compares the squared distance with the squared tolerance
/// in CGAL's exact kernel (Epeck: the inputs are doubles, hence rationals), so no rounding can
/// put a photon on the wrong side of the threshold. Only surfaces.cpp includes CGAL.
#include <photon/math/vec.hpp>
#include <photon/scene/description.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace photon::check {

/// One surface of the scene.
struct surface {
    enum class kind_type { plane, sphere };
    kind_type kind = kind_type::plane;
    std::string name;
    std::size_t material = 0;
    dvec3 point{0.0};  ///< plane: the point as written; sphere: the centre
    dvec3 normal{0.0}; ///< plane: the normal as written (not normalised)
    double radius = 0.0;
    // Derived in double, for the photon-to-cell mapping only (never for the on-surface decision):
    dvec3 unit_normal{0.0}, u_axis{0.0}, v_axis{0.0};

    [[nodiscard]] bool is_plane() const noexcept { return kind == kind_type::plane; }
    /// Distance from x, in double (for ranking candidate surfaces, not for the decision).
    [[nodiscard]] double distance(const dvec3& x) const noexcept;
    /// Two coordinates of a point on the surface: plane: (u, v) in its plane about `point`;
    /// sphere: (cos of the polar angle about +y, azimuth in [-pi, pi]).
    void coordinates(const dvec3& x, double& a, double& b) const noexcept;
};

/// The relative tolerance: a point x may lie 1e-5 * max(1, |x|_inf) from its surface.
inline constexpr double relative_tolerance = 1e-5;

/// The tolerance at x.
[[nodiscard]] double tolerance(const dvec3& x) noexcept;

/// The spheres and planes of a scene description, in its order (mesh objects are refused with a
/// `parse_error` at their block: photon-check knows spheres and planes only).
[[nodiscard]] std::vector<surface> surfaces_of(const scene_description& d);

/// Exact (CGAL Epeck): the distance from x to s is at most tolerance(x).
[[nodiscard]] bool on_surface(const surface& s, const dvec3& x);

/// Not on any surface.
inline constexpr std::size_t no_surface = static_cast<std::size_t>(-1);

/// The surface x is on: among the surfaces it is exactly within tolerance of, the nearest in
/// double; `no_surface` when there is none.
[[nodiscard]] std::size_t surface_of(const std::vector<surface>& surfaces, const dvec3& x);

/// Photons of one kind placed on the scene's surfaces.
struct placed_photons {
    std::vector<dvec3> points;
    std::vector<std::size_t> surface; ///< per point, or no_surface
};

/// The surface each photon is on (`surface_of` for each).
[[nodiscard]] placed_photons place_photons(const std::vector<surface>& surfaces, const std::vector<dvec3>& points);

} // namespace photon::check
