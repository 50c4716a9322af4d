// The chi-square helper checked against closed forms and tabulated quantiles before any
// statistical test relies on it.
#include "support/chi_square.hpp"
#include "support/statistical_plan.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace photon::test;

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
