#pragma once
/// \file
/// What a search maximises. Pluggable: an objective evaluates a layout (thread-safe, const)
/// and describes its search space; everything else about a search lives in search/.
#include <nlohmann/json.hpp>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/droplet_recording.hpp"
#include "core/droplet_result.hpp"

#include "objectives/evaluation.hpp"
#include "objectives/search_space.hpp"

namespace droptort {

/// Work an evaluation may leave undone because the optimizer's decisions cannot depend on it:
/// an optimizer declares what it reads (Evaluator::set_shortcuts), and the objective applies a
/// shortcut only where its own settings make the candidate's feasibility and fitness certain
/// without the rest. The candidates it applies to carry Evaluation::shortcut; every other
/// candidate is evaluated exactly as evaluate() does, bit for bit.
struct EvaluationShortcuts {
    /// A failed start decides the candidate (infeasible, fitness 0): its other droplets stop.
    bool stop_at_failure = false;
    /// Starts stuck past the infeasible share decide it (infeasible, fitness 0 under "reject"):
    /// its other droplets stop. Only for optimizers that read nothing of an infeasible
    /// candidate but its feasibility and fitness.
    bool stop_at_stuck = false;
    /// Porosity below (above) the constraint's band decides it (infeasible, fitness 0 under
    /// "reject"): it is not simulated.
    bool skip_below_band = false;
    bool skip_above_band = false;
    /// \> 0: record each simulated candidate's compact paths, a point every this many steps:
    /// probe_paths' result for it, bit for bit, without simulating it again.
    int path_every = 0;
    /// Racing over the starts, a statistical saving rather than an exact one (it can reject a
    /// candidate that all its starts would have kept, so it is an optimizer's setting, off by
    /// default). \> 0, under "reject": a first round of this many of the starts, spread over them
    /// (start floor(j n / race_starts) of n, j = 0, 1, ...), runs for every candidate; one whose
    /// first round gives a value below race_below is decided on it: status and shortcut
    /// "raced", infeasible, fitness 0, value, tortuosity, stuck_fraction and steps those of the
    /// first round. The others run their other starts and get a full run's Evaluation, bit for
    /// bit. A candidate's Evaluation depends on it, race_starts and race_below alone.
    int race_starts = 0;
    double race_below = 0.0;
};

/// Resumed droplets (core/droplet_recording.hpp), an exact saving for grain-wise moves: the
/// candidates of a batch resume their droplets from an earlier layout's recorded ones where
/// their grains leave them unchanged. Every Evaluation is what it would be without, bit for bit.
struct BatchRecordings {
    std::shared_ptr<const MediumRecording> parent;  ///< in: the earlier layout's droplets (null: none)
    bool record = false;                            ///< in: record each simulated candidate's droplets
    /// Out, per candidate: its droplets' recording (null where nothing was recorded), and the
    /// steps its droplets did not simulate because they resumed.
    std::vector<std::shared_ptr<const MediumRecording>> recorded;
    std::vector<long> resumed_steps;
};

/// The interface of what a search maximises: a layout in, an Evaluation out.
class Objective {
public:
    virtual ~Objective() = default;
    /// Must be safe to call from several threads at once and depend only on 'layout'.
    virtual Evaluation evaluate(std::span<const double> layout) const = 0;
    virtual const SearchSpace& space() const = 0;
    virtual std::string name() const = 0;
    virtual nlohmann::json settings() const = 0;
    /// The porosity constraint alone, cheap (no simulation): |phi - phi0| - tol, <= 0 is feasible.
    /// Optimizers with native constraints (COBYLA, ISRES, AUGLAG) call it.
    virtual double constraint(std::span<const double> layout) const = 0;
    /// > 0: every two grains' surfaces must stay at least this far apart (a layout that could be
    /// made); builders of layouts (the ramps decoder, the beam search) keep to it.
    virtual double min_gap() const { return 0.0; }
    /// What the droplets did in a layout, for optimizers that use it (path-guided moves): the
    /// compact centre-of-mass path of each of the objective's starts, a point every 'every'
    /// steps. A probe re-simulates a layout the optimizer has already evaluated; it is not an
    /// evaluation (the evaluator neither counts nor traces it) and depends only on 'layout', so
    /// a resumed search probes the same paths. Empty: this objective cannot tell.
    virtual std::vector<std::vector<PathPoint>> probe_paths(std::span<const double> layout, int every) const {
        (void)layout;
        (void)every;
        return {};
    }
    /// Evaluates a batch of layouts in parallel, one Evaluation per layout in order, allowed to
    /// take 'shortcuts'. With paths non-null and shortcuts.path_every \> 0, (*paths)[i] is what
    /// probe_paths(*layouts[i], shortcuts.path_every) would return, or empty where nothing was
    /// recorded (a candidate not simulated or stopped early). The default evaluates each layout
    /// with evaluate() on TBB threads, takes no shortcut and records nothing
    /// (objectives/tortuosity_objective.cpp). 'recordings', if given, asks for resumed droplets
    /// (BatchRecordings); an objective that cannot resume leaves its outputs empty.
    virtual std::vector<Evaluation> evaluate_batch(std::span<const std::vector<double>* const> layouts,
                                                   const EvaluationShortcuts& shortcuts,
                                                   std::vector<std::vector<std::vector<PathPoint>>>* paths,
                                                   BatchRecordings* recordings = nullptr) const;
};

}  // namespace droptort
