#include "search/best_file.hpp"

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/json_object.hpp"
#include "objectives/tortuosity_objective.hpp"

namespace droptort {

BestFile read_best_file(const nlohmann::json& j, const std::string& where) {
    if (schema_of(j) != kBestSchema)
        throw InputError(where, std::string("is not a ") + kBestSchema + " document");
    BestFile b;
    try {
    b.medium = medium_from_json(j.at("medium"), where + ".medium");
    if (j.contains("params")) b.params = params_from_json(j["params"], SimParams{}, where + ".params");
    nlohmann::json settings = j.at("objective").at("settings");
    settings.erase("free_grains");  // a restricted search's note, not a setting
    settings.erase("encoding");     // an encoded search's; best.json holds the decoded layout
    b.objective = objective_settings_from_json(settings, where + ".objective.settings", true);
    if (!j.at("value").is_number() || !j.at("tortuosity").is_number())
        throw InputError(where, "value and tortuosity must be numbers");
    b.value = j["value"].get<double>();
    b.tortuosity = j["tortuosity"].get<double>();
    } catch (const nlohmann::json::exception& e) {
        throw InputError(where, std::string("incomplete best file: ") + e.what());
    }
    return b;
}

}  // namespace droptort
