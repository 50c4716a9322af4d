#pragma once
/// \file
/// The statistics photon-check decides with (the tail probabilities are photon/stats/
/// distributions.hpp's, shared with the conformance tests):
/// - the chi-square survival function;
/// - Pearson's two-sample chi-square test of homogeneity on a 2 x K table of counts, with the
///   categories whose expected count is under 5 pooled (in order) until every pooled category
///   reaches 5;
/// - the large-sample two-sample test of equal means in 2-D (Hotelling's T^2 with unequal
///   covariances, referred to chi-square with 2 degrees of freedom);
/// - a two-proportion z statistic, and the Sidak level of one test in a family.
#include <photon/stats/distributions.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace photon::check {

/// P(X > x) for X ~ chi-square with `dof` degrees of freedom.
[[nodiscard]] inline double chi_square_sf(double x, double dof) { return stats::chi_square_survival(x, dof); }

/// The level of each of m tests so that the family's is alpha (Sidak).
[[nodiscard]] inline double sidak(double alpha, std::size_t m) { return stats::sidak_alpha(alpha, m); }

/// P(Z > z), Z standard normal.
[[nodiscard]] inline double normal_sf(double z) { return stats::normal_survival(z); }

/// The result of one test.
struct test_outcome {
    double statistic = 0.0;
    double dof = 0.0;
    double p = 1.0;
    std::size_t cells = 0; ///< categories after pooling
};

/// Pearson's chi-square test that two samples of counts over the same K categories come from
/// one distribution. Categories with expected count < 5 (in either row) are pooled with their
/// neighbours in order; a last pooled group still under 5 joins the previous one.
[[nodiscard]] inline test_outcome homogeneity(const std::vector<double>& a, const std::vector<double>& b) {
    double na = 0.0, nb = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        na += a[k];
        nb += b[k];
    }
    test_outcome out;
    if (na <= 0.0 || nb <= 0.0) return out;
    const double n = na + nb;
    const double min_share = std::fmin(na, nb) / n; // expected = column total * row share
    std::vector<double> pa, pb;
    double ca = 0.0, cb = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        ca += a[k];
        cb += b[k];
        if ((ca + cb) * min_share >= 5.0) {
            pa.push_back(ca);
            pb.push_back(cb);
            ca = cb = 0.0;
        }
    }
    if (ca + cb > 0.0) {
        if (pa.empty()) {
            pa.push_back(ca);
            pb.push_back(cb);
        } else {
            pa.back() += ca;
            pb.back() += cb;
        }
    }
    out.cells = pa.size();
    if (pa.size() < 2) return out;
    for (std::size_t k = 0; k < pa.size(); ++k) {
        const double column = pa[k] + pb[k];
        const double ea = column * na / n, eb = column * nb / n;
        out.statistic += (pa[k] - ea) * (pa[k] - ea) / ea + (pb[k] - eb) * (pb[k] - eb) / eb;
    }
    out.dof = double(pa.size() - 1);
    out.p = chi_square_sf(out.statistic, out.dof);
    return out;
}

/// Mean and covariance of 2-D points.
struct moments_2d {
    double n = 0.0;
    double mean[2] = {0.0, 0.0};
    double cov[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
};

/// Sample mean and (unbiased) covariance.
[[nodiscard]] inline moments_2d moments(const std::vector<double>& u, const std::vector<double>& v) {
    moments_2d m;
    m.n = double(u.size());
    if (u.empty()) return m;
    for (std::size_t i = 0; i < u.size(); ++i) {
        m.mean[0] += u[i];
        m.mean[1] += v[i];
    }
    m.mean[0] /= m.n;
    m.mean[1] /= m.n;
    for (std::size_t i = 0; i < u.size(); ++i) {
        const double d[2] = {u[i] - m.mean[0], v[i] - m.mean[1]};
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) m.cov[r][c] += d[r] * d[c];
    }
    const double denominator = m.n > 1.0 ? m.n - 1.0 : 1.0;
    for (auto& row : m.cov)
        for (double& x : row) x /= denominator;
    return m;
}

/// Two-sample test of equal 2-D means: T^2 = d' (S_a/n_a + S_b/n_b)^-1 d, chi-square(2) for large
/// samples (each sample here has hundreds of points at least, and bounded coordinates).
[[nodiscard]] inline test_outcome equal_means(const moments_2d& a, const moments_2d& b) {
    test_outcome out;
    out.dof = 2.0;
    if (a.n < 2.0 || b.n < 2.0) return out;
    double s[2][2];
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) s[r][c] = a.cov[r][c] / a.n + b.cov[r][c] / b.n;
    const double det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
    const double d0 = a.mean[0] - b.mean[0], d1 = a.mean[1] - b.mean[1];
    if (!(det > 0.0)) {
        out.statistic = (d0 == 0.0 && d1 == 0.0) ? 0.0 : std::numeric_limits<double>::infinity();
        out.p = out.statistic == 0.0 ? 1.0 : 0.0;
        return out;
    }
    out.statistic = (d0 * (s[1][1] * d0 - s[0][1] * d1) + d1 * (s[0][0] * d1 - s[1][0] * d0)) / det;
    out.p = chi_square_sf(out.statistic, 2.0);
    return out;
}

/// z statistic of p_a - p_b for two binomial proportions x_a / n_a and x_b / n_b (pooled).
[[nodiscard]] inline double two_proportion_z(double xa, double na, double xb, double nb) {
    if (na <= 0.0 || nb <= 0.0) return 0.0;
    const double p = (xa + xb) / (na + nb);
    const double se = std::sqrt(p * (1.0 - p) * (1.0 / na + 1.0 / nb));
    if (!(se > 0.0)) return 0.0;
    return (xa / na - xb / nb) / se;
}

} // namespace photon::check
