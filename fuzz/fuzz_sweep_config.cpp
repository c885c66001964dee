// droptort.sweep/1 (experiments/sweep_config): sweep_config_from_json and its round trip.
#include "experiments/sweep/sweep_config.hpp"
#include "fuzz_json.hpp"

DROPTORT_FUZZ_JSON(j, {
    const droptort::SweepConfig c = droptort::sweep_config_from_json(j, "config");
    (void)droptort::sweep_config_to_json(c).dump();
})
