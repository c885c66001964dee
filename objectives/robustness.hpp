#pragma once
/// \file
/// Held-out robustness of a layout (docs/model.md\#objectives-and-search): T over N fresh starts x0 + ε u (offsets never
/// seen by a search) at several ε, and over N starts spread across the whole top width (the
/// `inlet` level). This, not an objective's own value, judges a layout.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/medium.hpp"
#include "core/sim_params.hpp"

namespace droptort {

/// One level of a held-out report: T over fresh starts at one epsilon, or across the inlet.
struct RobustnessLevel {
    bool inlet = false;         ///< the inlet level: starts across the width, no epsilon
    double epsilon = 0.0;       ///< the jitter of x0 + ε u (unused by the inlet level)
    int starts = 0;
    double mean = 0.0;          ///< stuck and failed starts counted as T = 0
    double mean_exited = 0.0;   ///< over the starts that exited
    double median = 0.0;        ///< over the starts that exited
    double min = 0.0;           ///< over the starts that exited
    double stuck_fraction = 0.0;
    int failed = 0;
};

/// The held-out report's levels (a config's "robustness").
struct RobustnessSettings {
    int starts = 50;  ///< N fresh starts per level
    std::vector<double> epsilons = {1e-9, 1e-6, 1e-3};
    bool inlet = true;  ///< also the inlet level (after the epsilon levels)
    void validate() const;
};

/// The starts of every level, in report order: per epsilon x0 + ε u_k (x0 the middle), then,
/// if s.inlet, stratified across the top width: start k uniform in [k W / N, (k + 1) W / N).
/// All numbers come from a stream of 'seed' reserved for held-out starts (the offsets u_k
/// first, so the epsilon levels do not depend on the inlet switch), so they differ from every
/// objective's offsets.
std::vector<std::vector<double>> held_out_starts(const Medium& m, const RobustnessSettings& s, std::uint64_t seed);

/// The held-out report of a layout: every level of 's', its starts from held_out_starts().
std::vector<RobustnessLevel> held_out_robustness(const Medium& m, const SimParams& p,
                                                 const RobustnessSettings& s, std::uint64_t seed);

/// The settings as a config's "robustness" section, and their strict reading (InputError
/// naming the field under 'path').
nlohmann::json robustness_settings_to_json(const RobustnessSettings& s);
RobustnessSettings robustness_settings_from_json(const nlohmann::json& j, const std::string& path,
                                                 RobustnessSettings defaults = {});

/// One object per level: {"level": "epsilon", "epsilon": ε, ...} or {"level": "inlet",
/// "epsilon": null, ...}.
nlohmann::json robustness_to_json(const std::vector<RobustnessLevel>& levels);
/// Its inverse, strict: InputError naming the field under 'path' for anything else. A level
/// without "level" (files written before the inlet level) is an epsilon level.
std::vector<RobustnessLevel> robustness_from_json(const nlohmann::json& j, const std::string& path);

}  // namespace droptort
