#pragma once
/// \file
/// Test helpers for the statistical conformance tests: the chi-square survival function (from the
/// regularised incomplete gamma function, written out here so the tests depend on nothing but the
/// standard library), Pearson's test over cells with pooling of small expected counts, and the
/// Sidak-corrected level of one test in a run. Used only by tests/.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace photon::test {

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

/// Q(a, x) = 1 - P(a, x), a > 0, x >= 0, accurate in relative terms in the upper tail (tiny p).
[[nodiscard]] inline double gamma_q(double a, double x) {
    if (!(a > 0.0) || !(x >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
    if (x == 0.0) return 1.0;
    if (x < a + 1.0) return 1.0 - gamma_p_series(a, x);
    return gamma_q_continued_fraction(a, x);
}

/// P(X >= x) for X chi-square with `dof` degrees of freedom: Q(dof / 2, x / 2).
[[nodiscard]] inline double chi_square_survival(double x, double dof) { return gamma_q(dof / 2.0, x / 2.0); }

/// The level of each of m tests so that the chance that any of them rejects a true model is
/// `family_alpha` (Sidak: 1 - (1 - alpha)^(1/m), exact for independent tests).
[[nodiscard]] inline double sidak_alpha(double family_alpha, int m) {
    return -std::expm1(std::log1p(-family_alpha) / m);
}

/// What Pearson's test found.
struct chi_square_result {
    double statistic = 0.0;
    int dof = 0;
    double p_value = 1.0;
    std::size_t cells = 0;        ///< cells before pooling
    std::size_t pooled_cells = 0; ///< cells in the test after pooling
    /// Empty, or why the sample is impossible under the model (a count in a cell of probability 0).
    std::string impossible;
};

/// Pearson's chi-square of observed counts against expected counts (same total), with cells
/// whose expected count is under `min_expected` pooled: cells are sorted by expected count and the
/// smallest are merged until each merged cell expects at least `min_expected`; a remainder under
/// it joins the last merged cell. A cell of expected 0 with an observation makes p = 0.
/// Degrees of freedom: pooled cells - 1 (the total is fixed; no parameter is fitted).
[[nodiscard]] inline chi_square_result pearson_chi_square(const std::vector<double>& observed,
                                                          const std::vector<double>& expected,
                                                          double min_expected = 5.0) {
    if (observed.size() != expected.size()) throw std::invalid_argument("pearson_chi_square: sizes differ");
    chi_square_result out;
    out.cells = observed.size();
    std::vector<std::size_t> order(observed.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return expected[i] < expected[j]; });
    std::vector<std::pair<double, double>> cells; // (observed, expected)
    double pool_o = 0.0, pool_e = 0.0;
    for (std::size_t i : order) {
        if (expected[i] <= 0.0) {
            if (observed[i] > 0.0)
                out.impossible = "cell " + std::to_string(i) + " has probability 0 but " +
                                 std::to_string(observed[i]) + " observations";
            continue;
        }
        if (expected[i] >= min_expected && pool_e == 0.0) {
            cells.emplace_back(observed[i], expected[i]);
            continue;
        }
        pool_o += observed[i];
        pool_e += expected[i];
        if (pool_e >= min_expected) {
            cells.emplace_back(pool_o, pool_e);
            pool_o = pool_e = 0.0;
        }
    }
    if (pool_e > 0.0) {
        if (cells.empty()) cells.emplace_back(pool_o, pool_e);
        else {
            cells.back().first += pool_o;
            cells.back().second += pool_e;
        }
    }
    out.pooled_cells = cells.size();
    if (!out.impossible.empty()) {
        out.p_value = 0.0;
        out.statistic = std::numeric_limits<double>::infinity();
        return out;
    }
    for (const auto& [o, e] : cells) out.statistic += (o - e) * (o - e) / e;
    out.dof = static_cast<int>(cells.size()) - 1;
    out.p_value = out.dof > 0 ? chi_square_survival(out.statistic, out.dof) : 1.0;
    return out;
}

} // namespace photon::test
