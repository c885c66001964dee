#pragma once
// The max-tortuosity atlas: how tortuous can a medium be, for each porosity, grain radius and
// boundary, with grains free to overlap or kept apart by a minimum gap? A grid of cells, one
// search per cell and seed (the library's search session with the default search unless the
// config says otherwise), each cell's best layout judged on held-out starts (eps 1e-3 and the
// inlet), next to two yardsticks of the same cell: the mean T of random media (the sweep's
// figure: the paper's T(phi) for these grains) and T_chain, the length of one touching chain
// of the grains the porosity floor leaves visible (docs/model.md#chain-yardstick).
//
// Work units are runs (cell, seed) and references (cell): independent and deterministic, so
// `droptort atlas` hands them to MPI ranks and threads as the sweep does, checkpoints each as it
// ends and resumes a killed atlas to the uninterrupted result (with an evaluation budget; a
// time budget's runs end where the clock says).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/medium.hpp"
#include "objectives/robustness.hpp"
#include "search/budget.hpp"
#include "search/search_config.hpp"

namespace droptort {

inline constexpr const char* kAtlasSchema = "droptort.atlas/1";

struct AtlasCell {
    double porosity = 0.7;  // target porosity of the start medium
    double radius = 0.05;   // grain radius
    bool walls = false;     // solid side walls instead of periodic sides
    double gap = 0.0;       // > 0: grains kept apart: a non-overlapping start medium whose surfaces
                            // keep gap x radius, and the same minimum gap for every searched layout
    std::vector<std::uint64_t> seeds;  // the search seeds of this cell's runs
    // "phi0.70-r0.050-periodic", "...-walls", "...-gap0.13": unique within an atlas.
    std::string id() const;
};

struct AtlasConfig {
    std::vector<AtlasCell> cells;  // the grid's cells, then the listed ones (seeds merged)
    long evaluations = 0;          // per run; 0: none (a time budget)
    double seconds = 300.0;        // per run; 0: none
    double cpu_seconds = 0.0;      // per run, the process's CPU seconds (all threads); 0: none
    nlohmann::json search = nlohmann::json::object();  // droptort.search/1 fields every run starts from
    RobustnessSettings held_out = {50, {1e-3}, true};
    int reference_media = 10;      // random media per cell for the reference T ...
    int reference_droplets = 20;   // ... and droplets per medium
    std::uint64_t medium_seed = 1; // the start media's seed (the reference media's are derived)
    double width = 1.0, height = 1.0;
};

// Strict: unknown keys, bad values and duplicate cells are InputErrors naming the field. The
// grid ("porosities" x "radii" x "boundaries" x "gaps") and the listed "cells" are unioned.
AtlasConfig atlas_config_from_json(const nlohmann::json& j, const std::string& where);
// The resolved config (every cell listed with its seeds), as saved beside the results.
nlohmann::json atlas_config_to_json(const AtlasConfig& c);

// The cell's start medium (overlapping grains, or non-overlapping ones with the gap).
Medium atlas_medium(const AtlasConfig& c, const AtlasCell& cell);
// The search config of run (cell, seed): the atlas's search over the cell's medium.
SearchConfig atlas_search_config(const AtlasConfig& c, const AtlasCell& cell, std::uint64_t seed);
// T_chain of a start medium: sqrt(L^2 + H^2) / H with L = (2 r + gap) N_vis, N_vis the grains
// the porosity floor (phi0 - tolerance) leaves visible, at most the grain count.
double t_chain(const Medium& start, double porosity_tolerance, double min_gap);

// The random media's T at the cell's porosity, radius, boundary and gap.
struct CellReference {
    std::size_t cell = 0;
    int media = 0, media_with_exits = 0;
    long droplets = 0, stuck = 0, failed = 0;
    double mean_t = 0.0, se_t = 0.0;  // over media (each: mean T of its exited droplets)
    double porosity = 0.0;           // mean measured
};
CellReference atlas_reference(const AtlasConfig& c, std::size_t cell);

struct AtlasRun {
    std::size_t cell = 0;
    std::uint64_t seed = 0;
    nlohmann::json best;  // the run's best.json (droptort.best/1)
    double t_chain = 0.0;
    int grains = 0;
    double start_porosity = 0.0;
};
// One run: the search session of atlas_search_config, judged; 'progress' counts evaluations.
AtlasRun atlas_run(const AtlasConfig& c, std::size_t cell, std::uint64_t seed, Progress* progress);

nlohmann::json atlas_run_to_json(const AtlasRun& r);
AtlasRun atlas_run_from_json(const nlohmann::json& j, const std::string& where);
nlohmann::json atlas_reference_to_json(const CellReference& r);
CellReference atlas_reference_from_json(const nlohmann::json& j, const std::string& where);

// atlas.csv, atlas.md and summary.json over the runs and references given (runs in cell, seed
// order): those of the finished units while an atlas runs, every unit's at its end.
struct AtlasOutputs {
    std::string csv, markdown;
    nlohmann::json summary;
};
AtlasOutputs atlas_outputs(const AtlasConfig& c, const std::vector<AtlasRun>& runs,
                           const std::vector<CellReference>& references);

}  // namespace droptort
