#include "experiments/sweep/fits.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace droptort {

namespace {

// Residuals r_i = a - c phi_i^b - T_i and their Jacobian for Eigen's Levenberg-Marquardt.
struct PowerLawResiduals : Eigen::DenseFunctor<double> {
    std::span<const double> phi, t;
    PowerLawResiduals(std::span<const double> p, std::span<const double> tt)
        : Eigen::DenseFunctor<double>(3, static_cast<int>(p.size())), phi(p), t(tt) {}
    int operator()(const InputType& x, ValueType& f) const {
        for (std::size_t i = 0; i < phi.size(); ++i)
            f[static_cast<Eigen::Index>(i)] = x[0] - x[2] * std::pow(phi[i], x[1]) - t[i];
        return 0;
    }
    int df(const InputType& x, JacobianType& j) const {
        for (std::size_t i = 0; i < phi.size(); ++i) {
            const auto r = static_cast<Eigen::Index>(i);
            const double pb = std::pow(phi[i], x[1]);
            j(r, 0) = 1.0;
            j(r, 1) = -x[2] * pb * std::log(phi[i]);
            j(r, 2) = -pb;
        }
        return 0;
    }
};

double aic(double rss, std::size_t n, int k) {
    return static_cast<double>(n) * std::log(std::max(rss, 1e-300) / static_cast<double>(n)) + 2.0 * k;
}

}  // namespace

PowerLawFit fit_power_law(std::span<const double> phi, std::span<const double> t, double a0, double b0, double c0) {
    PowerLawFit out;
    const std::size_t n = phi.size();
    if (n < 4) return out;
    PowerLawResiduals fn(phi, t);
    Eigen::LevenbergMarquardt<PowerLawResiduals> lm(fn);
    lm.setXtol(1e-14);
    lm.setFtol(1e-14);
    lm.setMaxfev(10000);
    Eigen::VectorXd x(3);
    x << a0, b0, c0;
    const auto status = lm.minimize(x);
    out.converged = status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
                    status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
                    status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall ||
                    status == Eigen::LevenbergMarquardtSpace::CosinusTooSmall;
    out.a = x[0];
    out.b = x[1];
    out.c = x[2];
    Eigen::VectorXd f(static_cast<Eigen::Index>(n));
    fn(x, f);
    Eigen::MatrixXd j(static_cast<Eigen::Index>(n), 3);
    fn.df(x, j);
    out.rss = f.squaredNorm();
    for (std::size_t i = 0; i < n; ++i) out.residuals.push_back(-f[static_cast<Eigen::Index>(i)]);
    const double s2 = out.rss / static_cast<double>(n - 3);
    const Eigen::Matrix3d cov = s2 * (j.transpose() * j).inverse();
    out.se_a = std::sqrt(cov(0, 0));
    out.se_b = std::sqrt(cov(1, 1));
    out.se_c = std::sqrt(cov(2, 2));
    out.aic = aic(out.rss, n, 3);
    return out;
}

LogLawFit fit_log_law(std::span<const double> phi, std::span<const double> t) {
    // T - 1 = -p ln phi: one parameter through the origin, closed form.
    LogLawFit out;
    const std::size_t n = phi.size();
    if (n < 2) return out;
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = -std::log(phi[i]);
        sxy += x * (t[i] - 1.0);
        sxx += x * x;
    }
    out.p = sxy / sxx;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = t[i] - (1.0 - out.p * std::log(phi[i]));
        out.residuals.push_back(r);
        out.rss += r * r;
    }
    out.se_p = std::sqrt(out.rss / static_cast<double>(n - 1) / sxx);
    out.aic = aic(out.rss, n, 1);
    return out;
}

std::vector<BinPoint> bin_average(std::span<const double> phi, std::span<const double> t, BinBy by, int chunk) {
    std::vector<std::size_t> idx(phi.size());
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    const std::span<const double> key = by == BinBy::porosity ? phi : t;
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    std::vector<BinPoint> out;
    const std::size_t c = static_cast<std::size_t>(std::max(1, chunk));
    for (std::size_t s = 0; s < idx.size(); s += c) {
        const std::size_t e = std::min(idx.size(), s + c);
        if (e - s < (c + 1) / 2 && !out.empty()) break;
        BinPoint b{0, 0, 0, 0, static_cast<int>(e - s)};
        for (std::size_t k = s; k < e; ++k) {
            b.phi += phi[idx[k]];
            b.t += t[idx[k]];
        }
        b.phi /= b.n;
        b.t /= b.n;
        double vp = 0, vt = 0;
        for (std::size_t k = s; k < e; ++k) {
            vp += (phi[idx[k]] - b.phi) * (phi[idx[k]] - b.phi);
            vt += (t[idx[k]] - b.t) * (t[idx[k]] - b.t);
        }
        if (b.n > 1) {
            b.se_phi = std::sqrt(vp / (b.n - 1) / b.n);
            b.se_t = std::sqrt(vt / (b.n - 1) / b.n);
        }
        out.push_back(b);
    }
    return out;
}

}  // namespace droptort
