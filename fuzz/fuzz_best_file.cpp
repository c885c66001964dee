// droptort.best/1 (experiments/best_file): what `simulate --medium best.json` reads.
#include "search/best_file.hpp"
#include "fuzz_json.hpp"

DROPTORT_FUZZ_JSON(j, droptort::read_best_file(j, "best.json");)
