// droptort.params/1 (core/json_io): params_from_json over the defaults, validated.
#include "core/json_io.hpp"
#include "fuzz_json.hpp"

DROPTORT_FUZZ_JSON(j, droptort::params_from_json(j, droptort::SimParams{}, "params");)
