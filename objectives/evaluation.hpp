#pragma once
/// \file
/// What one evaluation of a grain layout measured: the objective's value, what an optimizer
/// maximises, and the feasibility the evaluator needs to keep the best honest.
#include <string>
#include <vector>

namespace droptort {

/// One layout's evaluation by an objective.
struct Evaluation {
    double value = 0.0;        ///< the objective's value (robust: mean T, stuck starts counted by policy)
    double fitness = 0.0;      ///< what optimizers maximise: value, or a penalised value if infeasible
    bool feasible = false;     ///< only feasible evaluations can become the best so far
    std::string status;        ///< "ok" | "stuck" | "porosity" | "gap" | "failed" | "raced"
    double tortuosity = 0.0;   ///< mean T of the droplets that exited (single: T of the one droplet)
    double porosity = 0.0;     ///< measured porosity of the layout
    double violation = 0.0;    ///< porosity constraint violation, >= 0
    double stuck_fraction = 0.0;
    int failed = 0;            ///< droplets whose run failed (NaN, blow-up)
    long steps = 0;            ///< time steps simulated, all droplets
    std::vector<int> touched_grains;  ///< union over the droplets, ascending
    /// Work left undone because the optimizer's decisions could not depend on it
    /// (EvaluationShortcuts): "" every droplet simulated to its end; "stopped" the droplets
    /// stopped once the ones that ended decided the candidate (value, tortuosity,
    /// stuck_fraction, failed, steps and touched_grains then cover only the starts that ended
    /// by the decision's step; the others count as contributing nothing, each with the
    /// decision's step in steps); "skipped" not simulated at all (its porosity decided it:
    /// status "porosity", value, tortuosity, stuck_fraction, failed and steps 0); "raced"
    /// decided on a first round of its starts (EvaluationShortcuts::race_starts).
    std::string shortcut;
};

}  // namespace droptort
