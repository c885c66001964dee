#include "search/search_config.hpp"

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/json_object.hpp"
#include "core/media_generators.hpp"
#include "core/json_file.hpp"
#include "search/registry.hpp"

namespace droptort {

SearchConfig search_config_from_json(const nlohmann::json& j, const std::string& where, bool written_by_droptort) {
    JsonObject o(j, where);
    SearchConfig c;
    std::string schema;
    if (o.get("schema", schema) && schema != kSearchSchema)
        throw InputError(o.path_of("schema"), std::string("must be \"") + kSearchSchema + "\" (got \"" + schema + "\")");
    if (const nlohmann::json* m = o.raw("medium")) {
        if (!m->is_null() && !m->is_string() && !m->is_object())
            throw InputError(o.path_of("medium"), "must be a file name or a droptort.medium/1 object");
        c.medium = *m;
    }
    if (const nlohmann::json* p = o.raw("params")) c.params = params_from_json(*p, SimParams{}, o.path_of("params"));
    if (const nlohmann::json* ob = o.raw("objective")) c.objective = objective_settings_from_json(*ob, o.path_of("objective"), written_by_droptort);
    o.get("optimizer", c.optimizer);
    if (const nlohmann::json* s = o.raw("optimizer_settings")) {
        if (!s->is_object()) throw InputError(o.path_of("optimizer_settings"), "must be an object");
        c.optimizer_settings = *s;
    }
    if (const nlohmann::json* b = o.raw("budget")) {
        JsonObject bo(*b, o.path_of("budget"));
        c.evaluations_given = bo.get("evaluations", c.evaluations);
        bo.get("seconds", c.seconds);
        bo.get("cpu_seconds", c.cpu_seconds);
        double t;
        if (bo.get("target", t)) c.target = t;
        bo.finish();
        if (c.evaluations < 1 || c.evaluations > 1000000000L)
            throw InputError(bo.path_of("evaluations"), "must be an integer in [1, 1000000000]");
        if (!(c.seconds >= 0.0 && c.seconds <= 1e7)) throw InputError(bo.path_of("seconds"), "must be in [0, 1e7]");
        if (!(c.cpu_seconds >= 0.0 && c.cpu_seconds <= 1e8))
            throw InputError(bo.path_of("cpu_seconds"), "must be in [0, 1e8] (0: none)");
    }
    if (const nlohmann::json* r = o.raw("restrict")) {
        JsonObject ro(*r, o.path_of("restrict"));
        ro.get("distance", c.restrict_distance);
        ro.finish();
        if (!(c.restrict_distance >= 0.0 && c.restrict_distance <= 10.0))
            throw InputError(ro.path_of("distance"), "must be in [0, 10] (0: every grain moves)");
    }
    if (const nlohmann::json* e = o.raw("encoding")) c.encoding = encoding_settings_from_json(*e, o.path_of("encoding"));
    if (const nlohmann::json* r = o.raw("robustness")) c.robustness = robustness_settings_from_json(*r, o.path_of("robustness"));
    o.get("seed", c.seed);
    o.finish();
    apply_budget_defaults(c);
    return c;
}

void apply_budget_defaults(SearchConfig& c) {
    if ((c.seconds > 0.0 || c.cpu_seconds > 0.0) && !c.evaluations_given) c.evaluations = kUnlimitedEvaluations;
}

void resolve_optimizer_settings(SearchConfig& c) {
    c.optimizer_settings = make_optimizer(c.optimizer, c.optimizer_settings)->settings();
}

nlohmann::json search_config_to_json(const SearchConfig& c) {
    nlohmann::json j = {{"schema", kSearchSchema},
                        {"medium", c.medium},
                        {"params", params_to_json(c.params)},
                        {"objective", objective_settings_to_json(c.objective)},
                        {"optimizer", c.optimizer},
                        {"optimizer_settings", c.optimizer_settings},
                        {"budget", {{"evaluations", c.evaluations}, {"seconds", c.seconds}}},
                        {"restrict", {{"distance", c.restrict_distance}}},
                        {"encoding", encoding_settings_to_json(c.encoding)},
                        {"robustness", robustness_settings_to_json(c.robustness)},
                        {"seed", c.seed}};
    // Written only when set, so that every config without it reads as before.
    if (c.cpu_seconds > 0.0) j["budget"]["cpu_seconds"] = c.cpu_seconds;
    if (c.target) j["budget"]["target"] = *c.target;
    return j;
}

Medium default_medium() {
    MediumSpec s;
    s.porosity = 0.7;
    s.radius = 0.05;
    s.seed = 1;
    return generate_medium(s);
}

Medium resolve_medium(const SearchConfig& c) {
    if (c.medium.is_null()) return default_medium();
    if (c.medium.is_string()) {
        const std::string file = c.medium.get<std::string>();
        nlohmann::json j = read_json_file(file, "medium");
        if (j.is_object() && j.contains("medium")) j = j["medium"];  // continue from a best.json
        return medium_from_json(j, file);
    }
    return medium_from_json(c.medium, "medium");
}

}  // namespace droptort
