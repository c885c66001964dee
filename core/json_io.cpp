#include "core/json_io.hpp"

#include <cmath>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/union_area.hpp"

namespace droptort {

using nlohmann::json;

namespace {

void check_schema(JsonObject& o, const char* expected) {
    std::string schema;
    if (!o.get("schema", schema)) throw InputError(o.path_of("schema"), std::string("is required (\"") + expected + "\")");
    if (schema != expected)
        throw InputError(o.path_of("schema"), "must be \"" + std::string(expected) + "\" (got \"" + schema + "\")");
}

// NaN and infinities have no JSON form; they are written as null.

}  // namespace

json medium_to_json(const Medium& m) {
    json grains = json::array();
    for (const Grain& g : m.grains) grains.push_back({{"x", g.x}, {"y", g.y}, {"r", g.r}});
    const GeneratorInfo& gi = m.generator;
    return {
        {"schema", kMediumSchema},
        {"domain", {{"width", m.domain.width}, {"height", m.domain.height}, {"periodic_x", m.domain.periodic_x}}},
        {"overlapping", m.overlapping},
        {"porosity", m.porosity},
        {"generator",
         {{"kind", gi.kind},
          {"seed", gi.seed},
          {"target_porosity", gi.target_porosity},
          {"nominal_porosity", gi.nominal_porosity},
          {"radius_min", gi.radius_min},
          {"radius_max", gi.radius_max},
          {"gap_factor", gi.gap_factor}}},
        {"grains", grains},
    };
}

Medium medium_from_json(const json& j, const std::string& path) {
    JsonObject o(j, path);
    check_schema(o, kMediumSchema);
    Medium m;
    {
        JsonObject d(o.need("domain"), o.path_of("domain"));
        d.get("width", m.domain.width);
        d.get("height", m.domain.height);
        d.get("periodic_x", m.domain.periodic_x);
        d.finish();
    }
    o.get("overlapping", m.overlapping);
    double stored_porosity = 0.0;
    o.get("porosity", stored_porosity);  // recomputed below; a hand-written value is ignored
    if (const json* g = o.raw("generator")) {
        JsonObject go(*g, o.path_of("generator"));
        GeneratorInfo& gi = m.generator;
        go.get("kind", gi.kind);
        go.get("seed", gi.seed);
        go.get("target_porosity", gi.target_porosity);
        go.get("nominal_porosity", gi.nominal_porosity);
        go.get("radius_min", gi.radius_min);
        go.get("radius_max", gi.radius_max);
        go.get("gap_factor", gi.gap_factor);
        go.finish();
    }
    const json& grains = o.need("grains");
    const std::string gp = o.path_of("grains");
    if (!grains.is_array()) throw InputError(gp, std::string("must be an array (got ") + grains.type_name() + ")");
    m.grains.reserve(grains.size());
    for (std::size_t i = 0; i < grains.size(); ++i) {
        JsonObject go(grains[i], gp + "[" + std::to_string(i) + "]");
        Grain g;
        g.x = json_double(go.need("x"), go.path_of("x"));
        g.y = json_double(go.need("y"), go.path_of("y"));
        g.r = json_double(go.need("r"), go.path_of("r"));
        go.finish();
        m.grains.push_back(g);
    }
    o.finish();
    try {
        m.validate();
    } catch (const InputError& e) {
        throw e.renamed(path.empty() ? e.field() : path + "." + e.field());
    }
    m.porosity = measured_porosity(m);
    return m;
}

json params_to_json(const SimParams& p) {
    return {
        {"schema", kParamsSchema},
        {"np", p.np},
        {"point_mass", p.point_mass},
        {"R0", p.R0},
        {"ks", p.ks},
        {"kd", p.kd},
        {"gravity", {p.gravity_x, p.gravity_y}},
        {"nRT", p.nRT},
        {"dt", p.dt},
        {"max_stretch", p.max_stretch},
        {"constraint_passes", p.constraint_passes},
        {"k_pen", p.k_pen},
        {"area_clamp", p.area_clamp},
        {"path_sample_interval", p.path_sample_interval},
        {"max_time", p.max_time},
        {"stuck_window", p.stuck_window},
        {"stuck_drop", p.stuck_drop},
        {"blowup_area", p.blowup_area},
    };
}

SimParams params_from_json(const json& j, const SimParams& base, const std::string& path) {
    JsonObject o(j, path);
    if (o.raw("schema")) check_schema(o, kParamsSchema);
    SimParams p = base;
    o.get("np", p.np);
    o.get("point_mass", p.point_mass);
    o.get("R0", p.R0);
    o.get("ks", p.ks);
    o.get("kd", p.kd);
    if (const json* g = o.raw("gravity")) {
        if (!g->is_array() || g->size() != 2)
            throw InputError(o.path_of("gravity"), "must be an array [gx, gy] of two numbers");
        p.gravity_x = json_double((*g)[0], o.path_of("gravity") + "[0]");
        p.gravity_y = json_double((*g)[1], o.path_of("gravity") + "[1]");
    }
    o.get("nRT", p.nRT);
    o.get("dt", p.dt);
    o.get("max_stretch", p.max_stretch);
    o.get("constraint_passes", p.constraint_passes);
    o.get("k_pen", p.k_pen);
    o.get("area_clamp", p.area_clamp);
    o.get("path_sample_interval", p.path_sample_interval);
    o.get("max_time", p.max_time);
    o.get("stuck_window", p.stuck_window);
    o.get("stuck_drop", p.stuck_drop);
    o.get("blowup_area", p.blowup_area);
    o.finish();
    try {
        p.validate();
    } catch (const InputError& e) {
        throw e.renamed(o.path_of(e.field().c_str()));
    }
    return p;
}

json result_to_json(const DropletResult& r, double porosity, const SimParams& p) {
    json j = {
        {"schema", kResultSchema},
        {"status", to_string(r.status)},
        {"tortuosity", finite_or_null(r.tortuosity)},
        {"path_length", finite_or_null(r.path_length)},
        {"steps", r.steps},
        {"sim_time", r.sim_time},
        {"x0", r.x0},
        {"touched_grains", r.touched_grains},
        {"pressure_clamps", r.pressure_clamps},
        {"porosity", porosity},
        {"params", params_to_json(p)},
    };
    if (!r.reason.empty()) j["reason"] = r.reason;
    if (r.reference_area > 0.0) {
        j["area"] = {{"reference_S0", r.reference_area},
                     {"ratio_min", r.area_min / r.reference_area},
                     {"ratio_max", r.area_max / r.reference_area}};
    }
    if (!r.path.empty()) {
        json path = json::array();
        for (const PathPoint& q : r.path) path.push_back({q.x, q.y});
        j["path"] = std::move(path);
    }
    return j;
}

}  // namespace droptort
