#pragma once
// A search's checkpoint.jsonl: a header line, then one EvalRecord per evaluation, appended
// and flushed as they happen. Read back by --resume.
#include <filesystem>
#include <vector>

#include "search/eval_record.hpp"

namespace droptort {

inline constexpr const char* kSearchCheckpointSchema = "droptort.checkpoint/1";

// The records after the header line. A torn last line (a killed writer) is cut off the file;
// a hand-edited line that is not a record is an InputError naming the file and line.
std::vector<EvalRecord> read_search_checkpoint(const std::filesystem::path& file);

}  // namespace droptort
