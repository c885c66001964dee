// droptort.compare/1 (experiments/compare_config).
#include "experiments/compare/compare_config.hpp"
#include "fuzz_json.hpp"

DROPTORT_FUZZ_JSON(j, droptort::compare_config_from_json(j, "config");)
