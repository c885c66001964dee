#pragma once
// The porosity sweep's computation (no files): one (porosity, medium) task simulates its
// droplets; outcomes are summarised per porosity and fitted. The command adds files,
// checkpoints and progress around it.
#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/droplet_result.hpp"
#include "experiments/sweep/fits.hpp"
#include "experiments/sweep/sweep_config.hpp"

namespace droptort {

struct DropletRow {
    double x0 = 0, tortuosity = 0, path_length = 0, sim_time = 0, area_min = 0, area_max = 0;
    long steps = 0;
    int touched = 0;
    Status status = Status::failed;
};

struct MediumOutcome {
    int variant = 0;  // 0: the reference params, v: SweepConfig::variants[v - 1]
    int porosity_index = 0, medium = 0;
    std::uint64_t seed = 0;
    double porosity = 0, nominal = 0;
    int grains = 0;
    std::vector<DropletRow> droplets;
    // Mean T of the droplets that exited (NaN if none), and its count.
    double mean_t() const;
    int exited() const;
};

// Medium seed of task (i, j), mixed so neighbouring tasks get unrelated streams.
std::uint64_t medium_seed(std::uint64_t seed, int porosity_index, int medium);
// Random start x of each droplet, from the medium's seed (stream 1).
std::vector<double> droplet_starts(std::uint64_t medium_seed, int n, double width);
// Generates the medium of task (i, j) and simulates its droplets with the params of variant v
// (reference_area: that variant's S0). The medium and the starts do not depend on v.
MediumOutcome run_medium(const SweepConfig& c, int variant, int porosity_index, int medium, double reference_area);

nlohmann::json outcome_to_json(const MediumOutcome& m);
MediumOutcome outcome_from_json(const nlohmann::json& j, const std::string& where);
// The media a killed sweep finished (DIR/checkpoint.jsonl, a torn last line cut off), each
// checked against the config: an index outside it (variant, porosity, medium), a repeated
// medium or a wrong droplet count is an InputError naming the line.
std::vector<MediumOutcome> read_sweep_checkpoint(const SweepConfig& c, const std::filesystem::path& file);

struct PorosityRow {
    double target = 0, porosity = 0;  // target and mean measured porosity
    int media = 0, media_with_exits = 0;
    long droplets = 0, exited = 0, stuck = 0, failed = 0;
    double mean_t = 0, se_t = 0;      // over media (each medium: mean T of its exited droplets)
};

// A row's fields as the summaries write them; stuck_fraction is the caller's (a row without
// droplets has 0 in the sweep's summary, null in the variants').
nlohmann::json porosity_row_to_json(const PorosityRow& r, double stuck_fraction);

// The rows of one variant (outcomes of other variants are skipped).
std::vector<PorosityRow> summarise(const SweepConfig& c, const std::vector<MediumOutcome>& outcomes, int variant = 0);

}  // namespace droptort
