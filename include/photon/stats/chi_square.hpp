#pragma once
/// \file
/// Pearson's chi-square tests over cells of counts, with one rule for small cells, shared by the
/// conformance tests, photon-check and the benchmarks:
/// - `pearson_chi_square`: one sample against expected counts (same total; no fitted parameter,
///   so dof = cells after pooling - 1);
/// - `homogeneity`: two samples over the same cells (a 2 x K table; dof = K after pooling - 1).
/// The pooling rule (`pool_small_cells`): the chi-square law of the statistic is an asymptotic
/// one, poor where a cell expects fewer than 5 (Cochran's rule), so cells expecting under 5 are
/// merged, smallest expected count first, until each merged cell expects at least 5; a remainder
/// still under 5 joins the last merged cell. In the two-sample test a cell's "expected count" is
/// the smaller of its two rows' (column total x row share). Cells expecting 0 are left out.
/// Tail probabilities come from distributions.hpp. Standard library only.
#include <photon/stats/distributions.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace photon::stats {

/// What a chi-square test found.
struct chi_square_result {
    double statistic = 0.0;
    int dof = 0;
    double p_value = 1.0;
    std::size_t cells = 0;        ///< cells before pooling
    std::size_t pooled_cells = 0; ///< cells in the test after pooling
    /// Empty, or why the sample is impossible under the model (a count in a cell of probability 0).
    std::string impossible;
};

/// Which merged cell each cell went to.
struct cell_pooling {
    /// Not in any merged cell: the cell expects 0.
    static constexpr std::size_t left_out = static_cast<std::size_t>(-1);
    std::vector<std::size_t> group; ///< per cell: its merged cell, or left_out
    std::size_t groups = 0;         ///< merged cells
};

/// The pooling rule (see the file comment) over per-cell expected counts.
[[nodiscard]] inline cell_pooling pool_small_cells(const std::vector<double>& expected, double min_expected = 5.0) {
    cell_pooling out;
    out.group.assign(expected.size(), cell_pooling::left_out);
    std::vector<std::size_t> order(expected.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    // Stable, so equal expected counts pool in cell order and the result is deterministic.
    std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return expected[i] < expected[j]; });
    double pool = 0.0;       // expected count of the merged cell being filled
    bool filling = false;    // a merged cell is open
    std::size_t last_closed = cell_pooling::left_out;
    for (std::size_t i : order) {
        if (!(expected[i] > 0.0)) continue;
        if (!filling) {
            out.group[i] = out.groups;
            if (expected[i] >= min_expected) {
                last_closed = out.groups++;
                continue;
            }
            filling = true;
            pool = expected[i];
        } else {
            out.group[i] = out.groups;
            pool += expected[i];
        }
        if (pool >= min_expected) {
            last_closed = out.groups++;
            filling = false;
        }
    }
    if (filling) {
        // A remainder under min_expected joins the last merged cell (or stands alone if it is all).
        if (last_closed == cell_pooling::left_out) ++out.groups;
        else
            for (std::size_t& g : out.group)
                if (g == out.groups) g = last_closed;
    }
    return out;
}

/// Sums per-cell values into the merged cells.
[[nodiscard]] inline std::vector<double> pooled(const cell_pooling& p, const std::vector<double>& values) {
    std::vector<double> out(p.groups, 0.0);
    for (std::size_t i = 0; i < values.size(); ++i)
        if (p.group[i] != cell_pooling::left_out) out[p.group[i]] += values[i];
    return out;
}

/// Pearson's chi-square of observed counts against expected counts (same total), cells under
/// `min_expected` pooled. A count in a cell expecting 0 makes p = 0 (`impossible` says where).
/// Degrees of freedom: pooled cells - 1 (the total is fixed; no parameter is fitted).
[[nodiscard]] inline chi_square_result pearson_chi_square(const std::vector<double>& observed,
                                                          const std::vector<double>& expected,
                                                          double min_expected = 5.0) {
    if (observed.size() != expected.size()) throw std::invalid_argument("pearson_chi_square: sizes differ");
    chi_square_result out;
    out.cells = observed.size();
    for (std::size_t i = 0; i < observed.size() && out.impossible.empty(); ++i)
        if (!(expected[i] > 0.0) && observed[i] > 0.0)
            out.impossible = "cell " + std::to_string(i) + " has probability 0 but " + std::to_string(observed[i]) +
                             " observations";
    const cell_pooling p = pool_small_cells(expected, min_expected);
    out.pooled_cells = p.groups;
    if (!out.impossible.empty()) {
        out.p_value = 0.0;
        out.statistic = std::numeric_limits<double>::infinity();
        return out;
    }
    const std::vector<double> o = pooled(p, observed), e = pooled(p, expected);
    for (std::size_t k = 0; k < o.size(); ++k) out.statistic += (o[k] - e[k]) * (o[k] - e[k]) / e[k];
    out.dof = static_cast<int>(o.size()) - 1;
    out.p_value = out.dof > 0 ? chi_square_survival(out.statistic, out.dof) : 1.0;
    return out;
}

/// Pearson's chi-square test that two samples of counts over the same cells come from one
/// distribution (homogeneity on the 2 x K table): expected a_k = (a_k + b_k) n_a / n, likewise
/// b_k. Cells whose smaller expected count is under `min_expected` are pooled. An empty sample
/// gives p = 1 and dof 0 (nothing to compare).
[[nodiscard]] inline chi_square_result homogeneity(const std::vector<double>& a, const std::vector<double>& b,
                                                   double min_expected = 5.0) {
    if (a.size() != b.size()) throw std::invalid_argument("homogeneity: sizes differ");
    chi_square_result out;
    out.cells = a.size();
    const double na = std::accumulate(a.begin(), a.end(), 0.0), nb = std::accumulate(b.begin(), b.end(), 0.0);
    if (!(na > 0.0) || !(nb > 0.0)) return out;
    const double n = na + nb, smaller_share = std::min(na, nb) / n;
    std::vector<double> smaller_expected(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) smaller_expected[k] = (a[k] + b[k]) * smaller_share;
    const cell_pooling p = pool_small_cells(smaller_expected, min_expected);
    out.pooled_cells = p.groups;
    if (p.groups < 2) return out;
    const std::vector<double> pa = pooled(p, a), pb = pooled(p, b);
    for (std::size_t k = 0; k < pa.size(); ++k) {
        const double column = pa[k] + pb[k];
        const double ea = column * na / n, eb = column * nb / n;
        out.statistic += (pa[k] - ea) * (pa[k] - ea) / ea + (pb[k] - eb) * (pb[k] - eb) / eb;
    }
    out.dof = static_cast<int>(pa.size()) - 1;
    out.p_value = chi_square_survival(out.statistic, out.dof);
    return out;
}

/// Independent chi-square results combined: the sum of independent chi-squares is a chi-square
/// with the summed degrees of freedom, so one p-value speaks for all.
[[nodiscard]] inline chi_square_result combined(const std::vector<chi_square_result>& parts) {
    chi_square_result out;
    for (const auto& r : parts) {
        out.statistic += r.statistic;
        out.dof += r.dof;
        out.cells += r.cells;
        out.pooled_cells += r.pooled_cells;
        if (out.impossible.empty()) out.impossible = r.impossible;
    }
    out.p_value = !out.impossible.empty() ? 0.0 : out.dof > 0 ? chi_square_survival(out.statistic, out.dof) : 1.0;
    return out;
}

} // namespace photon::stats
