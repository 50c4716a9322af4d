// The statistics of photon/stats/ (chi-square survival, pooling, Pearson one- and two-sample,
// Sidak, the two-sample tests of photon-check) checked against closed forms and tabulated quantiles before any
// statistical test relies on it.
#include "support/statistical_plan.hpp"

#include <photon/stats/chi_square.hpp>
#include <photon/stats/two_sample.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace photon::test;
using namespace photon::stats;

namespace {
// Closed forms: for even dof = 2k, P(X >= x) = exp(-x/2) sum_{i<k} (x/2)^i / i!;
// for dof = 1, P(X >= x) = erfc(sqrt(x/2)).
double survival_even(double x, int dof) {
    double term = 1.0, sum = 1.0;
    for (int i = 1; i < dof / 2; ++i) {
        term *= (x / 2.0) / i;
        sum += term;
    }
    return std::exp(-x / 2.0) * sum;
}
} // namespace

TEST_CASE("chi-square survival matches closed forms", "[stats][helper]") {
    for (double x : {0.01, 0.5, 1.0, 2.0, 3.0, 7.5, 20.0, 60.0, 200.0, 700.0}) {
        INFO("x = " << x);
        CHECK(chi_square_survival(x, 1) == Approx(std::erfc(std::sqrt(x / 2.0))).epsilon(1e-12));
        for (int dof : {2, 4, 10, 30, 100}) {
            INFO("dof = " << dof);
            const double want = survival_even(x, dof);
            // Relative accuracy also in the far tail, where the p-values of companions live.
            CHECK(chi_square_survival(x, dof) == Approx(want).epsilon(1e-10).margin(1e-300));
        }
    }
    CHECK(chi_square_survival(0.0, 5) == 1.0);
}

TEST_CASE("chi-square survival matches tabulated quantiles", "[stats][helper]") {
    // Upper quantiles from standard tables (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.4), given to
    // the digits they print: P(X >= q) = level.
    struct row { double q; int dof; double level; };
    const row rows[] = {{3.841, 1, 0.05},   {6.635, 1, 0.01},  {10.828, 1, 0.001}, {5.991, 2, 0.05},
                        {18.307, 10, 0.05}, {23.209, 10, 0.01}, {124.342, 100, 0.05}, {135.807, 100, 0.01},
                        {149.449, 100, 0.001}, {3.247, 10, 0.975}};
    for (const row& r : rows) {
        INFO("q = " << r.q << ", dof = " << r.dof);
        CHECK(chi_square_survival(r.q, r.dof) == Approx(r.level).epsilon(2e-3));
    }
}

TEST_CASE("Pearson's test pools cells under 5 and rejects impossible counts", "[stats][helper]") {
    // Expected 1, 1, 2, 2, 3, 40, 51 (total 100), taken smallest first: 1+1+2+2 = 6 makes one
    // pooled cell; the 3 left over joins the next cell (3+40); 51 stays: 3 cells, dof = 2.
    const std::vector<double> expected{1, 1, 2, 2, 3, 40, 51};
    const std::vector<double> observed{0, 2, 2, 2, 3, 41, 50};
    const chi_square_result r = pearson_chi_square(observed, expected);
    CHECK(r.cells == 7);
    CHECK(r.dof + 1 == static_cast<int>(r.pooled_cells));
    CHECK(r.pooled_cells == 3);
    CHECK(r.impossible.empty());
    // Pooled: 6 observed vs 6 expected; 3+41 = 44 vs 43; 50 vs 51.
    CHECK(r.statistic == Approx(1.0 / 43.0 + 1.0 / 51.0));
    CHECK(r.p_value == Approx(std::exp(-r.statistic / 2.0))); // dof 2

    const chi_square_result z = pearson_chi_square({1, 9, 90}, {0, 10, 90});
    CHECK(z.p_value == 0.0);
    CHECK_FALSE(z.impossible.empty());
    CHECK(pearson_chi_square({0, 10, 90}, {0, 10, 90}).p_value == 1.0);
}

TEST_CASE("Sidak's level makes the family level exact for independent tests", "[stats][helper]") {
    const double a = per_test_alpha();
    CHECK(1.0 - std::pow(1.0 - a, tests_in_run) == Approx(family_alpha).epsilon(1e-12));
    CHECK(a > family_alpha / tests_in_run); // Sidak is slightly less strict than Bonferroni
    CHECK(a < family_alpha);
    WARN("statistical plan: family alpha " << family_alpha << " over " << tests_in_run
                                            << " tests, per-test alpha " << a);
}

TEST_CASE("the pooling rule merges the smallest cells first, a remainder joins the last merged cell", "[stats][helper]") {
    // 1+1+2+2 = 6 closes merged cell 0; 3 opens cell 1 and 40 closes it; 51 stands alone.
    const cell_pooling a = pool_small_cells({1, 1, 2, 2, 3, 40, 51});
    CHECK(a.groups == 3);
    CHECK(a.group == std::vector<std::size_t>{0, 0, 0, 0, 1, 1, 2});
    // 3+3 = 6 closes cell 0, 3+3 cell 1; the last 3 is a remainder and joins cell 1.
    const cell_pooling b = pool_small_cells({3, 3, 3, 3, 3});
    CHECK(b.groups == 2);
    CHECK(b.group == std::vector<std::size_t>{0, 0, 1, 1, 1});
    // Cells expecting 0 are left out; all under 5 together make one cell.
    const cell_pooling c = pool_small_cells({0, 1, 2});
    CHECK(c.groups == 1);
    CHECK(c.group == std::vector<std::size_t>{cell_pooling::left_out, 0, 0});
    CHECK(pooled(a, {1, 1, 2, 2, 3, 40, 51}) == std::vector<double>{6, 43, 51});
}

TEST_CASE("the two-sample test matches the 2 x 2 closed form and pools by the smaller row", "[stats][helper]") {
    // 2 x 2: chi2 = n (ad - bc)^2 / (row and column totals) = 200 * 2000^2 / (100 * 100 * 80 * 120).
    const chi_square_result r = homogeneity({30, 70}, {50, 50});
    CHECK(r.statistic == Approx(200.0 * 2000.0 * 2000.0 / (100.0 * 100.0 * 80.0 * 120.0)).epsilon(1e-12));
    CHECK(r.dof == 1);
    CHECK(r.p_value == Approx(std::erfc(std::sqrt(r.statistic / 2.0))).epsilon(1e-12));
    // Proportional rows: statistic 0, p 1, dof 2.
    const chi_square_result same = homogeneity({100, 200, 300}, {200, 400, 600});
    CHECK(same.statistic == Approx(0.0).margin(1e-12));
    CHECK(same.dof == 2);
    // Rows of 110 each: the smaller row expects half of each column (1, 1, 8, 100): 1+1+8 merge.
    CHECK(homogeneity({1, 1, 8, 100}, {1, 1, 8, 100}).pooled_cells == 2);
    // Nothing to compare with an empty sample.
    CHECK(homogeneity({0, 0}, {5, 5}).p_value == 1.0);
}

TEST_CASE("independent chi-squares combine by summing statistics and degrees of freedom", "[stats][helper]") {
    chi_square_result a, b;
    a.statistic = 3.0;
    a.dof = 1;
    b.statistic = 5.0;
    b.dof = 3;
    const chi_square_result c = combined({a, b});
    CHECK(c.statistic == 8.0);
    CHECK(c.dof == 4);
    CHECK(c.p_value == Approx(survival_even(8.0, 4)).epsilon(1e-12));
}

TEST_CASE("the two-sample tests of photon-check match closed forms", "[stats][helper]") {
    // Four corners of a square: mean (1, 1), variances 4/3 (divisor n - 1), covariance 0.
    const moments_2d m = moments({0, 2, 0, 2}, {0, 0, 2, 2});
    CHECK(m.mean[0] == 1.0);
    CHECK(m.mean[1] == 1.0);
    CHECK(m.cov[0][0] == Approx(4.0 / 3.0));
    CHECK(m.cov[0][1] == Approx(0.0).margin(1e-15));
    // Diagonal covariances: T^2 = d0^2 / (4/100 + 4/100) = 12.5, chi-square(2): p = exp(-6.25).
    moments_2d a, b;
    a.n = b.n = 100.0;
    a.mean[0] = 1.0;
    a.cov[0][0] = b.cov[0][0] = 4.0;
    a.cov[1][1] = b.cov[1][1] = 1.0;
    const chi_square_result t = equal_means(a, b);
    CHECK(t.statistic == Approx(12.5).epsilon(1e-12));
    CHECK(t.p_value == Approx(std::exp(-6.25)).epsilon(1e-10));
    // 60/100 against 40/100: pooled p = 0.5, se = sqrt(0.25 * 0.02), z = 0.2 / se = 2 sqrt(2).
    CHECK(two_proportion_z(60, 100, 40, 100) == Approx(2.0 * std::sqrt(2.0)).epsilon(1e-12));
    CHECK(normal_survival(0.0) == 0.5);
    CHECK(normal_survival(1.959963984540054) == Approx(0.025).epsilon(1e-9));
    CHECK(sidak_alpha(0.001, 1) == Approx(0.001));
    CHECK(1.0 - std::pow(1.0 - sidak_alpha(0.001, 7), 7.0) == Approx(0.001).epsilon(1e-9));
}
