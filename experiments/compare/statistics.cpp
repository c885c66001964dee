#include "experiments/compare/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace droptort::stats {

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const double h = q * static_cast<double>(v.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Describe describe(const std::vector<double>& all) {
    std::vector<double> v;
    for (double x : all)
        if (!std::isnan(x)) v.push_back(x);
    Describe d;
    d.n = v.size();
    if (v.empty()) {
        d.mean = d.se = d.median = d.q1 = d.q3 = d.min = d.max = NAN;
        return d;
    }
    const double n = static_cast<double>(v.size());
    d.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
    double ss = 0;
    for (double x : v) ss += (x - d.mean) * (x - d.mean);
    d.se = v.size() > 1 ? std::sqrt(ss / (n - 1) / n) : NAN;
    d.median = quantile(v, 0.5);
    d.q1 = quantile(v, 0.25);
    d.q3 = quantile(v, 0.75);
    d.min = *std::min_element(v.begin(), v.end());
    d.max = *std::max_element(v.begin(), v.end());
    return d;
}

namespace {

// Number of orderings of n1 a's and n2 b's with U = k, for every k (Mann & Whitney 1947's
// recursion f(n1, n2, k) = f(n1 - 1, n2, k - n2) + f(n1, n2 - 1, k)), as doubles.
std::vector<double> u_counts(std::size_t n1, std::size_t n2) {
    // table[j] holds the counts for (i, j) while i grows.
    std::vector<std::vector<double>> prev(n2 + 1), cur(n2 + 1);
    for (std::size_t j = 0; j <= n2; ++j) prev[j] = {1.0};  // i = 0: U = 0 only
    for (std::size_t i = 1; i <= n1; ++i) {
        cur[0] = {1.0};
        for (std::size_t j = 1; j <= n2; ++j) {
            std::vector<double> f(i * j + 1, 0.0);
            for (std::size_t k = 0; k < prev[j].size(); ++k)
                f[k + j] += prev[j][k];  // last is an a: beats j b's
            for (std::size_t k = 0; k < cur[j - 1].size(); ++k)
                f[k] += cur[j - 1][k];  // last is a b
            cur[j] = std::move(f);
        }
        std::swap(prev, cur);
    }
    return prev[n2];
}

}  // namespace

MannWhitney mann_whitney_u(const std::vector<double>& a, const std::vector<double>& b,
                           std::size_t exact_max) {
    MannWhitney r;
    const std::size_t n1 = a.size(), n2 = b.size();
    if (n1 == 0 || n2 == 0) return r;
    // Ranks of the pooled sample, ties sharing their mean rank.
    std::vector<std::pair<double, int>> pooled;
    for (double x : a) pooled.push_back({x, 0});
    for (double x : b) pooled.push_back({x, 1});
    std::sort(pooled.begin(), pooled.end(),
              [](const auto& p, const auto& q) { return p.first < q.first; });
    const double n = static_cast<double>(n1 + n2);
    double rank_sum_a = 0, tie_term = 0;
    bool ties = false;
    for (std::size_t i = 0; i < pooled.size();) {
        std::size_t j = i;
        while (j < pooled.size() && pooled[j].first == pooled[i].first) ++j;
        const double t = static_cast<double>(j - i);
        const double mean_rank = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));
        for (std::size_t k = i; k < j; ++k)
            if (pooled[k].second == 0) rank_sum_a += mean_rank;
        if (j - i > 1) {
            ties = true;
            tie_term += t * t * t - t;
        }
        i = j;
    }
    const double n1d = static_cast<double>(n1), n2d = static_cast<double>(n2);
    r.u = rank_sum_a - n1d * (n1d + 1) / 2;
    const double mu = n1d * n2d / 2;
    const double var = n1d * n2d / 12 * ((n + 1) - tie_term / (n * (n - 1)));
    r.z = var > 0 ? std::max(0.0, std::fabs(r.u - mu) - 0.5) / std::sqrt(var) : 0.0;
    if (r.u < mu) r.z = -r.z;
    r.p = var > 0 ? std::min(1.0, std::erfc(std::fabs(r.z) / std::sqrt(2.0))) : 1.0;
    if (!ties && n1 <= exact_max && n2 <= exact_max) {
        const std::vector<double> f = u_counts(n1, n2);
        const double total = std::accumulate(f.begin(), f.end(), 0.0);
        // The null distribution is symmetric: P(U >= max(U1, U2)) on both sides.
        const std::size_t hi = static_cast<std::size_t>(std::max(r.u, n1d * n2d - r.u));
        double tail = 0;
        for (std::size_t k = hi; k < f.size(); ++k) tail += f[k];
        r.p = std::min(1.0, 2 * tail / total);
        r.exact = true;
    }
    return r;
}

std::vector<double> holm(const std::vector<double>& p) {
    const std::size_t m = p.size();
    std::vector<std::size_t> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t i, std::size_t j) { return p[i] < p[j]; });
    std::vector<double> adj(m);
    double running = 0;
    for (std::size_t k = 0; k < m; ++k) {
        running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
        adj[order[k]] = running;
    }
    return adj;
}

long first_hit(const std::vector<long>& evaluation, const std::vector<double>& best,
               double target) {
    for (std::size_t i = 0; i < evaluation.size() && i < best.size(); ++i)
        if (best[i] >= target) return evaluation[i];  // NaN (no feasible yet) never reaches
    return 0;
}

double ert(const std::vector<TargetHit>& runs) {
    double spent = 0;
    long successes = 0;
    for (const TargetHit& r : runs) {
        spent += static_cast<double>(r.hit > 0 ? r.hit : r.spent);
        successes += r.hit > 0;
    }
    return successes ? spent / static_cast<double>(successes)
                     : std::numeric_limits<double>::infinity();
}

std::vector<double> ecdf(const std::vector<long>& hits, const std::vector<long>& at) {
    std::vector<long> h;
    for (long x : hits)
        if (x > 0) h.push_back(x);
    std::sort(h.begin(), h.end());
    std::vector<double> out;
    for (long e : at) {
        const auto k = std::upper_bound(h.begin(), h.end(), e) - h.begin();
        out.push_back(hits.empty() ? NAN
                                   : static_cast<double>(k) / static_cast<double>(hits.size()));
    }
    return out;
}

}  // namespace droptort::stats
