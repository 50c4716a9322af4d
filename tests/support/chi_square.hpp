#pragma once
/// \file
/// Test helpers for the statistical conformance tests: Pearson's test over cells with pooling of
/// small expected counts, over the tail probabilities of photon/stats/distributions.hpp (the
/// chi-square survival function from the regularised incomplete gamma function, the Sidak
/// level). Used only by tests/.
#include <photon/stats/distributions.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace photon::test {

using stats::chi_square_survival;
using stats::gamma_p_series;
using stats::gamma_q;
using stats::gamma_q_continued_fraction;

/// The level of each of m tests of a run with family level `family_alpha` (Sidak).
[[nodiscard]] inline double sidak_alpha(double family_alpha, int m) {
    return stats::sidak_alpha(family_alpha, static_cast<std::size_t>(m));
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
