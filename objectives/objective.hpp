#pragma once
/// \file
/// What a search maximises. Pluggable: an objective evaluates a layout (thread-safe, const)
/// and describes its search space; everything else about a search lives in search/.
#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <vector>

#include "core/droplet_result.hpp"

#include "objectives/evaluation.hpp"
#include "objectives/search_space.hpp"

namespace droptort {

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
};

}  // namespace droptort
