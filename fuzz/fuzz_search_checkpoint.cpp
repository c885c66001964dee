// A whole search checkpoint.jsonl as --resume reads it: experiments/file_io
// read_json_lines_truncating (torn lines) and experiments/search_checkpoint.
#include "search/search_checkpoint.hpp"
#include "fuzz_json.hpp"

DROPTORT_FUZZ_FILE(path, droptort::read_search_checkpoint(path);)
