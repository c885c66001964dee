#include "experiments/compare/compare_checkpoint.hpp"

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "experiments/output/file_io.hpp"

namespace droptort {

CompareCheckpoint read_compare_checkpoint(const std::filesystem::path& file, std::size_t runs) {
    CompareCheckpoint c;
    c.runs.resize(runs);
    const auto lines = read_json_lines_truncating(file);
    if (lines.empty()) return c;
    if (schema_of(lines.front()) != kCompareCheckpointSchema)
        throw InputError("--out", "'" + file.string() + "' is not a droptort compare checkpoint");
    c.has_header = true;
    for (std::size_t n = 1; n < lines.size(); ++n) {
        const std::string where = file.string() + ":" + std::to_string(n + 1);
        RunResult r = run_from_json(lines[n], where);
        if (r.run < 0 || static_cast<std::size_t>(r.run) >= runs)
            throw InputError("--out", where + ": run id out of range [0, " + std::to_string(runs) + ")");
        c.runs[static_cast<std::size_t>(r.run)] = std::move(r);
    }
    return c;
}

}  // namespace droptort
