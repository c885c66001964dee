#pragma once
// Fits and averages of sweep data (paper Section 4-5): the power law T = a - c phi^b (Eq. 6),
// the hydrodynamic log law T = 1 - p ln phi (Eq. 7), and the two ways of averaging scattered
// per-medium points (Fig. 7).
#include <span>
#include <vector>

namespace droptort {

struct PowerLawFit {
    double a = 0, b = 0, c = 0;
    double se_a = 0, se_b = 0, se_c = 0;  // from s^2 (J^T J)^-1, s^2 = RSS / (n - 3)
    double rss = 0, aic = 0;              // AIC = n ln(RSS / n) + 2k
    std::vector<double> residuals;        // data - model
    bool converged = false;
};

struct LogLawFit {
    double p = 0, se_p = 0;
    double rss = 0, aic = 0;
    std::vector<double> residuals;
};

// Unweighted least squares (as the paper's), Levenberg-Marquardt from Eigen.
PowerLawFit fit_power_law(std::span<const double> phi, std::span<const double> t, double a0 = 1.6,
                          double b0 = 4.0, double c0 = 0.6);
LogLawFit fit_log_law(std::span<const double> phi, std::span<const double> t);

struct BinPoint {
    double phi, t;     // means of the bin
    double se_phi, se_t;  // standard errors within the bin
    int n;
};

// Sorts the points by the key (porosity or tortuosity) and averages consecutive chunks of
// 'chunk' points; a last partial chunk is kept when it has at least half as many.
enum class BinBy { porosity, tortuosity };
std::vector<BinPoint> bin_average(std::span<const double> phi, std::span<const double> t, BinBy by, int chunk);

}  // namespace droptort
