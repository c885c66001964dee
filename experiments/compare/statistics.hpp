#pragma once
// Plain statistics for comparing optimizers (COCO/BBOB, IOHprofiler, Nevergrad practice):
// summaries, the Mann-Whitney U test, Holm-Bonferroni, expected running time and the ECDF of
// target hits. Free functions over plain values; nothing here knows about droplets.
#include <cstddef>
#include <vector>

namespace droptort::stats {

// Quantile q in [0, 1] by linear interpolation between order statistics (Hyndman & Fan
// type 7, numpy's default). NaN for an empty sample.
double quantile(std::vector<double> v, double q);

struct Describe {
    std::size_t n = 0;
    double mean = 0, se = 0;  // standard error of the mean (NaN for n < 2)
    double median = 0, q1 = 0, q3 = 0, min = 0, max = 0;
};
// NaN entries are skipped (n counts the rest).
Describe describe(const std::vector<double>& v);

struct MannWhitney {
    double u = 0;        // U of the first sample: pairs with a > b, plus half the ties
    double z = 0;        // normal approximation, continuity-corrected, tie-corrected variance
    double p = 1;        // two-sided
    bool exact = false;  // p from the exact null distribution (small samples without ties)
};
// Two-sided Mann-Whitney U test of a against b. Exact p when there are no ties and both
// samples have at most 'exact_max' values; otherwise the normal approximation with the
// tie correction of the variance and a continuity correction of 0.5 (scipy's defaults).
MannWhitney mann_whitney_u(const std::vector<double>& a, const std::vector<double>& b,
                           std::size_t exact_max = 8);

// Holm-Bonferroni adjusted p-values, in the order given (monotone, capped at 1).
std::vector<double> holm(const std::vector<double>& p);

// One run's view of one target: the first evaluation that reached it (0: never) and the
// evaluations the run spent in all.
struct TargetHit {
    long hit = 0;
    long spent = 0;
};
// The first evaluation whose best-so-far reaches 'target' (>=, maximisation) in a trace of
// (evaluation, best so far) pairs in evaluation order; 0 when none does.
long first_hit(const std::vector<long>& evaluation, const std::vector<double>& best, double target);
// Expected running time (COCO): evaluations of all runs, a successful run counting those up
// to its hit and a failed run its whole spend, divided by the successful runs; +inf if none.
double ert(const std::vector<TargetHit>& runs);
// The ECDF of (run, target) pairs: the fraction of 'hits' (0 = never) that are <= each of
// 'at' (COCO's runtime distribution over targets).
std::vector<double> ecdf(const std::vector<long>& hits, const std::vector<long>& at);

}  // namespace droptort::stats
