// A whole compare checkpoint.jsonl as a rerun of `droptort compare` reads it.
#include "experiments/compare/compare_checkpoint.hpp"
#include "fuzz_json.hpp"

DROPTORT_FUZZ_FILE(path, droptort::read_compare_checkpoint(path, 64);)
