#pragma once
/// \file
/// The one budget every optimizer runs under (the NLopt lesson: uniform stopping rules).
#include <atomic>

namespace droptort {

/// Live counters for a progress display, shared by an evaluator and its multi-start children
/// (records of children reach the trace only when a run ends; these move at once).
struct Progress {
    std::atomic<long> evaluations{0};
    std::atomic<long> failed{0};  ///< evaluations whose simulation failed (NaN, blow-up)
    std::atomic<double> best{-1e300};
};

/// When a search stops: evaluations, wall time, CPU time, a target value or a cancel flag,
/// whichever comes first.
struct Budget {
    long max_evaluations = 1000;
    double max_seconds = 0.0;           ///< 0: no time limit
    /// The process's CPU seconds (every thread's, from the search's start): 0 no limit. On a
    /// shared machine other work lengthens the wall time but not this, so a run gets the
    /// same compute whatever else is running (5 minutes on 2 cores: 600).
    double max_cpu_seconds = 0.0;
    bool has_target = false;            ///< stop once the best feasible value reaches target
    double target = 0.0;
    const std::atomic<bool>* cancel = nullptr;  ///< set by Ctrl-C: stop after the batch in flight
    Progress* progress = nullptr;
};

}  // namespace droptort
