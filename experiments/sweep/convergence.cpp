#include "experiments/sweep/convergence.hpp"

#include <cmath>
#include <stdexcept>

#include "core/random_stream.hpp"

namespace droptort {

namespace {

double sd_of(const std::vector<double>& v) {
    if (v.size() < 2) return NAN;
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace

PairedDifference paired_difference(std::span<const double> a, std::span<const double> b) {
    if (a.size() != b.size())
        throw std::invalid_argument("paired_difference: a and b differ in length");
    std::vector<double> d;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (std::isfinite(a[k]) && std::isfinite(b[k])) d.push_back(b[k] - a[k]);
    PairedDifference r;
    r.pairs = static_cast<int>(d.size());
    if (d.empty()) return {NAN, NAN, 0};
    for (double x : d) r.mean += x;
    r.mean /= static_cast<double>(d.size());
    r.se = sd_of(d) / std::sqrt(static_cast<double>(d.size()));
    return r;
}

double observed_order(double t_fine, double t_mid, double t_coarse, double ratio) {
    const double coarse = t_coarse - t_mid, fine = t_mid - t_fine;
    if (!(coarse * fine > 0.0)) return NAN;  // opposite signs, a zero, or NaN
    return std::log(coarse / fine) / std::log(ratio);
}

double richardson_limit(double t_fine, double t_coarse, double ratio, double order) {
    return t_fine + (t_fine - t_coarse) / (std::pow(ratio, order) - 1.0);
}

RichardsonEstimate richardson(std::span<const double> h, std::span<const double> t,
                              double assumed_order) {
    if (h.size() != t.size() || h.size() < 2)
        throw std::invalid_argument("richardson: needs >= 2 levels of (h, T)");
    const double ratio = h[0] / h[1];
    if (!(ratio > 1.0)) throw std::invalid_argument("richardson: h must decrease");
    for (std::size_t k = 1; k < h.size(); ++k)
        if (std::abs(h[k - 1] / h[k] - ratio) > 1e-9 * ratio)
            throw std::invalid_argument("richardson: h must have one ratio between levels");
    if (!(assumed_order > 0.0))
        throw std::invalid_argument("richardson: assumed order must be > 0");
    RichardsonEstimate e;
    e.ratio = ratio;
    e.assumed_order = assumed_order;
    const std::size_t n = h.size();
    e.limit_assumed = richardson_limit(t[n - 1], t[n - 2], ratio, assumed_order);
    e.order = n >= 3 ? observed_order(t[n - 1], t[n - 2], t[n - 3], ratio) : NAN;
    // An order near 0 puts the limit at infinity: it is reported as NaN rather than as a
    // number dominated by noise.
    e.limit = std::isfinite(e.order) && e.order > 1e-3
                  ? richardson_limit(t[n - 1], t[n - 2], ratio, e.order)
                  : NAN;
    return e;
}

RichardsonWithErrors richardson_bootstrap(std::span<const double> h,
                                          const std::vector<std::vector<double>>& values,
                                          double assumed_order, int replicates,
                                          std::uint64_t seed) {
    if (values.size() != h.size())
        throw std::invalid_argument("richardson_bootstrap: one row of values per level");
    const std::size_t levels = h.size();
    std::vector<std::size_t> common;
    for (std::size_t j = 0; j < (levels ? values[0].size() : 0); ++j) {
        bool ok = true;
        for (const auto& row : values) ok = ok && j < row.size() && std::isfinite(row[j]);
        if (ok) common.push_back(j);
    }
    RichardsonWithErrors r;
    r.media = static_cast<int>(common.size());
    auto means_of = [&](const std::vector<std::size_t>& pick) {
        std::vector<double> m(levels, 0.0);
        for (std::size_t l = 0; l < levels; ++l) {
            for (std::size_t j : pick) m[l] += values[l][j];
            m[l] /= static_cast<double>(pick.size());
        }
        return m;
    };
    if (common.empty()) {
        r.level_mean.assign(levels, NAN);
        r.level_se.assign(levels, NAN);
        r.estimate = richardson(h, r.level_mean, assumed_order);
        r.se_order = r.se_limit = r.se_limit_assumed = NAN;
        r.se_minus_limit.assign(levels, NAN);
        r.se_minus_limit_assumed.assign(levels, NAN);
        return r;
    }
    r.level_mean = means_of(common);
    for (std::size_t l = 0; l < levels; ++l) {
        std::vector<double> v;
        for (std::size_t j : common) v.push_back(values[l][j]);
        r.level_se.push_back(sd_of(v) / std::sqrt(static_cast<double>(v.size())));
    }
    r.estimate = richardson(h, r.level_mean, assumed_order);
    RandomStream rng(seed, 0xb007);
    std::vector<double> orders, limits, assumed;
    std::vector<std::vector<double>> minus(levels), minus_assumed(levels);
    int undefined = 0;
    std::vector<std::size_t> pick(common.size());
    for (int b = 0; b < replicates; ++b) {
        for (std::size_t& p : pick) p = common[rng.below(common.size())];
        const std::vector<double> m = means_of(pick);
        const RichardsonEstimate e = richardson(h, m, assumed_order);
        assumed.push_back(e.limit_assumed);
        for (std::size_t l = 0; l < levels; ++l) minus_assumed[l].push_back(m[l] - e.limit_assumed);
        if (std::isfinite(e.order) && std::isfinite(e.limit)) {
            orders.push_back(e.order);
            limits.push_back(e.limit);
            for (std::size_t l = 0; l < levels; ++l) minus[l].push_back(m[l] - e.limit);
        } else {
            ++undefined;
        }
    }
    for (std::size_t l = 0; l < levels; ++l) {
        r.se_minus_limit.push_back(sd_of(minus[l]));
        r.se_minus_limit_assumed.push_back(sd_of(minus_assumed[l]));
    }
    r.se_order = sd_of(orders);
    r.se_limit = sd_of(limits);
    r.se_limit_assumed = sd_of(assumed);
    r.undefined_order_fraction = replicates > 0 ? static_cast<double>(undefined) / replicates : NAN;
    return r;
}

}  // namespace droptort
