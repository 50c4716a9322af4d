#pragma once
// The exact law of a k-nearest-neighbour density estimate over N independent uniform points on a
// surface of area A, at a point that is not one of them: the area fraction U of the disc reaching
// the k-th nearest is Beta(k, N - k + 1), since P(U <= u) = P(Binomial(N, u) >= k). A box-filter
// estimate of photons of equal power P is k P / (A U). These give the interval the estimate lies in
// with probability 1 - 2 alpha, from U's alpha and 1 - alpha quantiles (bisection on the exact
// binomial tail; no normal approximation: 1/U is skewed to the right).
#include <cmath>
#include <cstddef>

namespace photon_test {

/// P(Binomial(n, u) >= k), summed exactly in logs.
inline double binomial_at_least(std::size_t n, std::size_t k, double u) {
    if (u <= 0.0) return k == 0 ? 1.0 : 0.0;
    if (u >= 1.0) return 1.0;
    double below = 0.0; // P(X < k)
    for (std::size_t i = 0; i < k; ++i)
        below += std::exp(std::lgamma(double(n) + 1) - std::lgamma(double(i) + 1) - std::lgamma(double(n - i) + 1) +
                          double(i) * std::log(u) + double(n - i) * std::log1p(-u));
    return std::max(0.0, 1.0 - below);
}

/// The u with P(U <= u) = p for U ~ Beta(k, n - k + 1).
inline double beta_knn_quantile(std::size_t n, std::size_t k, double p) {
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 200; ++it) {
        const double mid = (lo + hi) / 2.0;
        (binomial_at_least(n, k, mid) < p ? lo : hi) = mid;
    }
    return (lo + hi) / 2.0;
}

/// [lo, hi] holding k P / (A U) with probability 1 - 2 alpha (P, A given by `scale` = k P / A).
struct interval {
    double lo, hi;
};
inline interval knn_estimate_interval(std::size_t n, std::size_t k, double scale, double alpha) {
    return {scale / beta_knn_quantile(n, k, 1.0 - alpha), scale / beta_knn_quantile(n, k, alpha)};
}

} // namespace photon_test
