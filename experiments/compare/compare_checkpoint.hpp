#pragma once
// A comparison's checkpoint.jsonl: a header line, then one finished run per line, appended
// and flushed as runs end. Read back when a stopped comparison is run again.
#include <filesystem>
#include <optional>
#include <vector>

#include "experiments/compare/compare.hpp"

namespace droptort {

inline constexpr const char* kCompareCheckpointSchema = "droptort.compare-checkpoint/1";

struct CompareCheckpoint {
    bool has_header = false;                // false: a new (or empty) file
    std::vector<std::optional<RunResult>> runs;  // by run id: the finished ones
};

// A torn last line (a killed writer) is cut off the file; a foreign header, a line that is not
// a run, or a run id outside [0, runs) is an InputError naming the file and line.
CompareCheckpoint read_compare_checkpoint(const std::filesystem::path& file, std::size_t runs);

}  // namespace droptort
