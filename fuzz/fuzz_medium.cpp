// droptort.medium/1 (core/json_io): medium_from_json, which also measures the porosity.
#include "core/json_io.hpp"
#include "fuzz_json.hpp"

DROPTORT_FUZZ_JSON(j, droptort::medium_from_json(j, "medium");)
