#pragma once
/// \file
/// The significance plan of the statistical conformance tests (tests/conformance/).
///
/// A run performs `tests_in_run` chi-square tests of models we claim are right. We want a wrong
/// verdict on a correct implementation in at most 1 run in 100 (`family_alpha` = 0.01): with
/// fixed seeds a false alarm would not go away on a rerun, so it must be rare, while 0.01 still
/// leaves the tests their power (each companion test, run on a deliberately wrong model, must
/// reach a p-value a million times below the per-test level, see `companion_p_max`).
/// Sidak's correction (photon/stats/distributions.hpp) gives each test the level 1 - (1 - 0.01)^(1/m).
///
/// The tests counted in `tests_in_run` (keep the list and the number in step):
///  1-3  spec direction: y marginal (arcsine), azimuth marginal (uniform), joint (y, azimuth)
///  4    uniform sphere: joint (z, azimuth)
///  5-7  cosine hemisphere about +z, about -z (the frame's singular side), about a tilted normal
///  8-11 roulette: four materials with a random outcome (Kd+Ks=1 twice, two with absorption)
///  12   uniform hemisphere against its own law (the control of the cosine companion)
#include <photon/stats/distributions.hpp>

namespace photon::test {

inline constexpr double family_alpha = 0.01;
inline constexpr int tests_in_run = 12;

/// The level each counted test uses.
[[nodiscard]] inline double per_test_alpha() { return stats::sidak_alpha(family_alpha, tests_in_run); }

/// A companion test (the same test run on a wrong model) must give p below this.
[[nodiscard]] inline double companion_p_max() { return per_test_alpha() * 1e-6; }

} // namespace photon::test
