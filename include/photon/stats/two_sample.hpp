#pragma once
/// \file
/// Large-sample two-sample tests beside the chi-square tests of chi_square.hpp, used by
/// photon-check to compare a file with a reference run:
/// - equal means of 2-D points (Hotelling's T^2 with unequal covariances, referred to chi-square
///   with 2 degrees of freedom, valid for large samples of bounded coordinates);
/// - the z statistic of the difference of two binomial proportions (pooled variance).
/// Standard library only.
#include <photon/stats/chi_square.hpp>
#include <photon/stats/distributions.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace photon::stats {

/// Mean and (unbiased) covariance of 2-D points.
struct moments_2d {
    double n = 0.0;
    double mean[2] = {0.0, 0.0};
    double cov[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
};

/// The sample moments of the points (u[i], v[i]).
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
/// samples. A singular covariance gives p = 1 for equal means and p = 0 otherwise.
[[nodiscard]] inline chi_square_result equal_means(const moments_2d& a, const moments_2d& b) {
    chi_square_result out;
    out.dof = 2;
    if (a.n < 2.0 || b.n < 2.0) {
        out.dof = 0;
        return out;
    }
    double s[2][2];
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) s[r][c] = a.cov[r][c] / a.n + b.cov[r][c] / b.n;
    const double det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
    const double d0 = a.mean[0] - b.mean[0], d1 = a.mean[1] - b.mean[1];
    if (!(det > 0.0)) {
        out.statistic = (d0 == 0.0 && d1 == 0.0) ? 0.0 : std::numeric_limits<double>::infinity();
        out.p_value = out.statistic == 0.0 ? 1.0 : 0.0;
        return out;
    }
    // d' S^-1 d with S^-1 = adj(S) / det.
    out.statistic = (d0 * (s[1][1] * d0 - s[0][1] * d1) + d1 * (s[0][0] * d1 - s[1][0] * d0)) / det;
    out.p_value = chi_square_survival(out.statistic, 2.0);
    return out;
}

/// z statistic of p_a - p_b for two binomial proportions x_a / n_a and x_b / n_b, with the pooled
/// variance p (1 - p) (1/n_a + 1/n_b), p = (x_a + x_b) / (n_a + n_b); 0 when it is undefined.
[[nodiscard]] inline double two_proportion_z(double xa, double na, double xb, double nb) {
    if (na <= 0.0 || nb <= 0.0) return 0.0;
    const double p = (xa + xb) / (na + nb);
    const double se = std::sqrt(p * (1.0 - p) * (1.0 / na + 1.0 / nb));
    if (!(se > 0.0)) return 0.0;
    return (xa / na - xb / nb) / se;
}

} // namespace photon::stats
