#pragma once
/// \file
/// Tail probabilities for the conformance tests and photon-check: the chi-square and normal
/// survival functions and the Sidak level. Written out (standard library only) so that neither
/// the tests nor the tool needs a statistics package.
#include <cmath>
#include <cstddef>
#include <limits>

namespace photon::stats {

/// Regularised lower incomplete gamma P(a, x) by its power series (Numerical Recipes 6.2.5):
/// converges fast for x < a + 1.
[[nodiscard]] inline double gamma_p_series(double a, double x) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
        term *= x / (a + n);
        sum += term;
        if (std::fabs(term) < std::fabs(sum) * 1e-17) break;
    }
    return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

/// Regularised upper incomplete gamma Q(a, x) by its continued fraction, evaluated with the
/// modified Lentz method (Numerical Recipes 6.2.7): converges fast for x >= a + 1.
[[nodiscard]] inline double gamma_q_continued_fraction(double a, double x) {
    constexpr double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::fabs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::fabs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        if (std::fabs(delta - 1.0) < 1e-16) break;
    }
    return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

/// Q(a, x) = 1 - P(a, x) for a > 0, x >= 0 (NaN otherwise), accurate in relative terms in the
/// upper tail, where tiny p-values live.
[[nodiscard]] inline double gamma_q(double a, double x) {
    if (!(a > 0.0) || !(x >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
    if (x == 0.0) return 1.0;
    if (x < a + 1.0) return std::fmax(0.0, 1.0 - gamma_p_series(a, x));
    return gamma_q_continued_fraction(a, x);
}

/// P(X >= x) for X chi-square with `dof` degrees of freedom: Q(dof / 2, x / 2).
[[nodiscard]] inline double chi_square_survival(double x, double dof) {
    return gamma_q(dof / 2.0, x / 2.0);
}

/// P(Z > z) for Z standard normal.
[[nodiscard]] inline double normal_survival(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

/// The level of each of m tests so that the chance that any of them rejects a true model is
/// `family_alpha` (Sidak: 1 - (1 - alpha)^(1/m), exact for independent tests).
[[nodiscard]] inline double sidak_alpha(double family_alpha, std::size_t m) {
    return m == 0 ? family_alpha : -std::expm1(std::log1p(-family_alpha) / double(m));
}

} // namespace photon::stats
