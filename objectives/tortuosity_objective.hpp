#pragma once
/// \file
/// Droplet tortuosity of a grain layout (docs/model.md\#objectives-and-search): the paper's `single` objective (T of one
/// droplet started at the middle top) and the default `robust` one (mean T over K starts
/// x0 + ε u_k, offsets u_k drawn once per search: common random numbers), optionally with M
/// more starts spread over the whole top width (x = (k + v_k) W / M), so that a layout which
/// traps the droplets entering elsewhere than the middle pays for it in the search.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/droplet_result.hpp"
#include "core/medium.hpp"
#include "core/settings_table.hpp"
#include "core/sim_params.hpp"
#include "objectives/objective.hpp"

namespace droptort {

/// The settings of the tortuosity objective (a config's "objective"); the defaults are the default search's.
struct ObjectiveSettings {
    std::string kind = "robust";    ///< "single" | "robust"
    int starts = 16;                ///< K, robust only
    double jitter = 1e-3;           ///< ε, robust only
    std::vector<double> offsets;    ///< u_k in [-1, 1]; empty: drawn from the seed
    bool middle = true;             ///< drawn offsets: u_0 = 0, the first start the exact middle
    int inlet_starts = 16;          ///< M, robust only: starts across the width after the K above
    std::vector<double> inlet_offsets;  ///< v_k in [0, 1); empty: drawn from the seed
    double stuck_value = 0.0;       ///< T a stuck start contributes to the mean
    double max_stuck_fraction = 0.25;  ///< robust: more stuck starts than this is infeasible
    double porosity_tolerance = 0.02;  ///< |phi - phi0| <= tol
    std::string infeasible = "reject";  ///< "reject": fitness 0 | "penalty": value - penalty (1 + violation / tol)
    double penalty = 1.0;
    double min_gap = 0.0;           ///< > 0: grains' surfaces at least this far apart, else infeasible ("gap")

    void validate() const;  ///< throws InputError naming the field (the table's checks)
};

/// The objective's settings table: parsing, validation, the settings written back and the
/// reference (core/settings_table.hpp). Settings of the robust objective given with
/// kind "single" are errors, not silently ignored.
const SettingsTable<ObjectiveSettings>& objective_settings_table();

/// The settings as a config's "objective" section: the settings that apply to the kind, offsets
/// only where given, so a config without them reads back the same.
nlohmann::json objective_settings_to_json(const ObjectiveSettings& s);
/// Its inverse, strict (a "start_porosity", which best.json writes for information, is skipped).
/// 'written_by_droptort': settings droptort saved itself (best.json, a search's config.json),
/// where older versions wrote the robust settings for the single objective too (read and
/// unused there), left out inlet_starts when it was 0 and had no middle start (the defaults
/// then).
ObjectiveSettings objective_settings_from_json(const nlohmann::json& j, const std::string& path,
                                               bool written_by_droptort = false);

/// The single and robust objectives over a medium's grain layout.
class TortuosityObjective final : public Objective {
public:
    /// 'start' is the starting layout (its porosity is phi0); offsets are drawn from 'seed'
    /// unless given in the settings.
    TortuosityObjective(Medium start, SimParams params, ObjectiveSettings settings, std::uint64_t seed);

    Evaluation evaluate(std::span<const double> layout) const override;
    const SearchSpace& space() const override { return space_; }
    std::string name() const override { return settings_.kind; }
    nlohmann::json settings() const override;
    double constraint(std::span<const double> layout) const override;
    double min_gap() const override { return settings_.min_gap; }
    std::vector<std::vector<PathPoint>> probe_paths(std::span<const double> layout, int every) const override;
    /// The batch pooled over every thread (simulate_droplet_groups), with the shortcuts the
    /// settings allow: stop_at_failure always, stop_at_stuck and the porosity skips under
    /// infeasible "reject" only (under "penalty" an infeasible fitness needs the value).
    /// With 'recordings', the droplets resume from recordings->parent and are recorded (the
    /// robust objective's batch kernel; the single objective's one droplet runs on the scalar
    /// kernel, which records nothing).
    std::vector<Evaluation> evaluate_batch(std::span<const std::vector<double>* const> layouts,
                                           const EvaluationShortcuts& shortcuts,
                                           std::vector<std::vector<std::vector<PathPoint>>>* paths,
                                           BatchRecordings* recordings = nullptr) const override;

    /// The droplet starts, in order: x0 + ε u_k (single: the middle), then (k + v_k) W / M.
    const std::vector<double>& start_xs() const { return starts_; }
    double start_porosity() const { return phi0_; }
    const Medium& base() const { return base_; }
    const SimParams& params() const { return params_; }
    /// The value and the rest from already simulated droplets (used by evaluate and replays).
    Evaluation score(const Medium& layout_medium, const std::vector<DropletResult>& drops) const;

private:
    // score() over the starts with ended[k] (all when null); the others count as contributing
    // nothing but 'cut_steps' steps each (a group stopped at its decision).
    Evaluation tally(const Medium& m, const std::vector<DropletResult>& drops, const std::vector<std::uint8_t>* ended,
                     long cut_steps) const;
    // What evaluate() decides before any droplet (non-finite grains, the gap), or nothing.
    std::optional<Evaluation> before_simulation(Medium& m) const;
    /// How far a porosity lies outside the band phi0 +- porosity_tolerance (0 inside it).
    double violation_of(double porosity) const {
        return std::max(0.0, std::abs(porosity - phi0_) - settings_.porosity_tolerance);
    }

    Medium base_;
    SimParams params_;
    ObjectiveSettings settings_;
    SearchSpace space_;
    std::vector<double> starts_;
    double phi0_;
};

}  // namespace droptort
