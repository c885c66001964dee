#pragma once
/// \file
/// Everything a `droptort search` run is: one JSON document (droptort.search/1), every field
/// optional with a default, flags overriding it. The resolved config is saved beside the
/// results so that --resume continues exactly the same search. Its defaults are the one default
/// search (`droptort search` without flags, droptort.search() and the main job alike; `droptort
/// search --print-config` prints it): the ramp search with the robust objective over 16 starts
/// at the middle and 16 across the inlet, 3 000 evaluations.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/medium.hpp"
#include "core/sim_params.hpp"
#include "objectives/chain_encoding.hpp"
#include "objectives/robustness.hpp"
#include "objectives/tortuosity_objective.hpp"
#include "search/budget.hpp"

namespace droptort {

inline constexpr const char* kSearchSchema = "droptort.search/1";

/// A search's config: the fields of droptort.search/1; the defaults are the default search.
struct SearchConfig {
    nlohmann::json medium;        ///< null: the embedded default medium; a string: a file; an object: inline
    SimParams params;
    ObjectiveSettings objective;
    std::string optimizer = "ramp-search";  ///< the best measured (results/search/README.md)
    nlohmann::json optimizer_settings = nlohmann::json::object();
    /// The budget: whichever of evaluations, seconds and CPU seconds comes first. A time
    /// budget alone (seconds or cpu_seconds > 0, evaluations never given) means no evaluation
    /// limit: apply_budget_defaults.
    long evaluations = 3000;
    bool evaluations_given = false;  ///< by the config or a flag (not written: the saved config gives it)
    double seconds = 0.0;         ///< 0: no time limit
    double cpu_seconds = 0.0;     ///< the process's CPU seconds, all threads (Budget::max_cpu_seconds); 0: none
    std::optional<double> target;
    double restrict_distance = 0.0;  ///< \> 0: only grains within this distance of the start's paths move
    EncodingSettings encoding;       ///< "chains": search over the chain encoding's parameters
    RobustnessSettings robustness;
    std::uint64_t seed = 1;
};

/// The evaluation budget of a time budget alone: no limit that a search could reach.
inline constexpr long kUnlimitedEvaluations = 1000000000L;
/// A time or CPU-time budget with no evaluation budget given: evaluations = kUnlimitedEvaluations.
void apply_budget_defaults(SearchConfig& c);

/// Parses a config document strictly (unknown keys and wrong types name their path) and
/// applies apply_budget_defaults. 'written_by_droptort': a search's own saved config.json
/// (see objective_settings_from_json).
SearchConfig search_config_from_json(const nlohmann::json& j, const std::string& where,
                                     bool written_by_droptort = false);
/// The optimizer's settings checked against its table and resolved (every default filled
/// in), as --print-config and config.json show them. InputError names a bad one.
void resolve_optimizer_settings(SearchConfig& c);
nlohmann::json search_config_to_json(const SearchConfig& c);
/// The embedded default medium: overlapping discs, r = 0.05, target porosity 0.7, seed 1.
Medium default_medium();
/// The config's medium (file paths relative to the working directory).
Medium resolve_medium(const SearchConfig& c);

}  // namespace droptort
