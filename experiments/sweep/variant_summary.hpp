#pragma once
// What a sweep with paired variants reports (issue 15): per variant and porosity the mean T,
// its paired difference from the reference on the same media and starts, the fit's change,
// and the Richardson extrapolation over the variants that differ from the reference only in dt.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/sweep/sweep.hpp"

namespace droptort {

struct VariantReport {
    nlohmann::json summary;      // summary.json's "variants"
    std::string table_csv;       // variants/table.csv: one row per (variant, porosity)
    std::string richardson_csv;  // variants/richardson.csv: one row per (porosity, dt level)
    std::string media_csv;       // variants/media.csv: one row per (variant, medium)
};

// outcomes: every variant's media, complete. bootstrap_replicates: resamples of media for the
// SEs of the fit differences and of the extrapolation (fixed seed: same input, same bits).
VariantReport summarise_variants(const SweepConfig& c, const std::vector<MediumOutcome>& outcomes,
                                 int bootstrap_replicates = 1000);

}  // namespace droptort
