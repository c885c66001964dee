// One line of a search's checkpoint.jsonl (search/eval_record): record_from_json and back.
#include "fuzz_json.hpp"
#include "search/eval_record.hpp"

DROPTORT_FUZZ_JSON(j, (void)droptort::record_to_json(droptort::record_from_json(j, "checkpoint:2")).dump();)
