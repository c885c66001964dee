// droptort.compare/1 (experiments/compare_config, from branch compare): enable it by adding
// compare_config to DROPTORT_FUZZ_TARGETS in fuzz/CMakeLists.txt once both branches are merged.
#include "experiments/compare_config.hpp"
#include "fuzz_json.hpp"

DROPTORT_FUZZ_JSON(j, droptort::compare_config_from_json(j, "config");)
