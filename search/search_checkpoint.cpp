#include "search/search_checkpoint.hpp"

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/json_file.hpp"

namespace droptort {

std::vector<EvalRecord> read_search_checkpoint(const std::filesystem::path& file) {
    const auto lines = read_json_lines_truncating(file);
    std::vector<EvalRecord> out;
    if (!lines.empty() && schema_of(lines.front()) != kSearchCheckpointSchema)
        throw InputError("--resume", "'" + file.string() + "' is not a droptort checkpoint");
    for (std::size_t n = 1; n < lines.size(); ++n)
        out.push_back(record_from_json(lines[n], file.string() + ":" + std::to_string(n + 1)));
    return out;
}

}  // namespace droptort
