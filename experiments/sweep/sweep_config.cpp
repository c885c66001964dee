#include "experiments/sweep/sweep_config.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include "core/input_error.hpp"
#include "core/json_io.hpp"
#include "core/json_object.hpp"
#include "core/media_generators.hpp"
#include "experiments/output/file_io.hpp"

namespace droptort {

namespace {

bool porosity_ok(double p) { return p > 0.0 && p < 1.0; }

// A medium the sweep will generate must be one generate_medium accepts (e.g. not more grains
// than kMaxGrains); checked before any work, under the config field that asks for it.
void check_medium(double porosity, bool overlapping, const SweepConfig& c, const std::string& field) {
    MediumSpec spec;
    spec.porosity = porosity;
    spec.overlapping = overlapping;
    spec.radius = c.radius;
    spec.radius_max = c.radius_max;
    try {
        spec.validate();
    } catch (const InputError& e) {
        throw InputError(field, e.problem());
    }
}

// "params" is an object of fields (missing ones keep base's) or the file name of a preset
// (droptort.params/1, e.g. experiments/params/converged.json), relative to the config's folder.
SimParams params_entry(const nlohmann::json& v, const SimParams& base, const std::string& field,
                       const std::string& config_file) {
    if (v.is_string()) {
        std::filesystem::path f(v.get<std::string>());
        if (f.is_relative()) f = std::filesystem::path(config_file).parent_path() / f;
        return params_from_json(read_json_file(f.string(), field), base, field);
    }
    if (!v.is_object()) throw InputError(field, "must be an object of parameters or a preset file name");
    return params_from_json(v, base, field);
}

bool safe_name(const std::string& n) {
    if (n.empty() || n.size() > 64) return false;
    for (char ch : n)
        if (ch == ',' || ch == '"' || ch == '\n' || ch == '\r') return false;
    return true;
}

}  // namespace

const std::string& SweepConfig::name_of(int v) const {
    static const std::string ref = kReferenceVariant;
    return v == 0 ? ref : variants[static_cast<std::size_t>(v - 1)].name;
}

SweepConfig sweep_config_from_json(const nlohmann::json& j, const std::string& where) {
    JsonObject o(j, where);
    SweepConfig c;
    std::string schema;
    if (o.get("schema", schema) && schema != kSweepSchema)
        throw InputError(o.path_of("schema"), std::string("must be \"") + kSweepSchema + "\"");
    o.get("porosities", c.porosities);
    for (std::size_t i = 0; i < c.porosities.size(); ++i)
        require(porosity_ok(c.porosities[i]), o.path_of("porosities") + "[" + std::to_string(i) + "]", "in (0, 1)");
    o.get("media", c.media);
    o.get("droplets", c.droplets);
    o.get("radius", c.radius);
    o.get("radius_max", c.radius_max);
    o.get("seed", c.seed);
    o.get("averaging_chunk", c.averaging_chunk);
    if (const nlohmann::json* p = o.raw("params")) c.params = params_entry(*p, SimParams{}, o.path_of("params"), where);
    if (const nlohmann::json* vs = o.raw("variants")) {
        const std::string vp = o.path_of("variants");
        if (!vs->is_array() || vs->size() > 64) throw InputError(vp, "must be an array of at most 64 variants");
        std::set<std::string> names = {kReferenceVariant};
        for (std::size_t k = 0; k < vs->size(); ++k) {
            JsonObject vo((*vs)[k], vp + "[" + std::to_string(k) + "]");
            SweepConfig::Variant v;
            vo.get("name", v.name);
            require(safe_name(v.name) && names.insert(v.name).second, vo.path_of("name"),
                    "a unique name of 1 to 64 characters without comma, quote or newline, not \"reference\"");
            v.params = params_entry(vo.need("params"), c.params, vo.path_of("params"), where);
            vo.finish();
            c.variants.push_back(std::move(v));
        }
    }
    require(c.media >= 1 && c.media <= 100000, o.path_of("media"), "an integer in [1, 100000]");
    require(c.droplets >= 1 && c.droplets <= 100000, o.path_of("droplets"), "an integer in [1, 100000]");
    require(c.radius > 0.0 && c.radius < 0.5, o.path_of("radius"), "in (0, 0.5)");
    require(c.radius_max == 0.0 || (c.radius_max >= c.radius && c.radius_max < 0.5), o.path_of("radius_max"),
            "0 or in [radius, 0.5)");
    require(c.averaging_chunk >= 1, o.path_of("averaging_chunk"), "an integer >= 1");
    const double total = static_cast<double>(c.porosities.size()) * c.media * c.droplets * c.variant_count();
    require(total <= kMaxSweepDroplets, o.path_of("droplets"),
            "such that porosities x media x droplets x (1 + variants) is at most " + number_text(kMaxSweepDroplets) + " (got " +
                number_text(total) + ")");
    for (std::size_t i = 0; i < c.porosities.size(); ++i)
        check_medium(c.porosities[i], true, c, o.path_of("porosities") + "[" + std::to_string(i) + "]");
    if (const nlohmann::json* f = o.raw("fig3")) {
        JsonObject fo(*f, o.path_of("fig3"));
        fo.get("porosity", c.fig3.porosity);
        fo.get("droplets", c.fig3.droplets);
        fo.get("seed", c.fig3.seed);
        fo.finish();
        require(porosity_ok(c.fig3.porosity), fo.path_of("porosity"), "in (0, 1)");
        check_medium(c.fig3.porosity, true, c, fo.path_of("porosity"));
        require(c.fig3.droplets >= 0 && c.fig3.droplets <= 100000, fo.path_of("droplets"), "an integer in [0, 100000]");
    }
    if (const nlohmann::json* f = o.raw("fig5")) {
        JsonObject fo(*f, o.path_of("fig5"));
        fo.get("porosity", c.fig5.porosity);
        fo.get("gap", c.fig5.gap);
        fo.get("seed", c.fig5.seed);
        fo.finish();
        require(c.fig5.porosity == 0.0 || porosity_ok(c.fig5.porosity), fo.path_of("porosity"), "0 (skip) or in (0, 1)");
        require(c.fig5.gap >= 0.0 && c.fig5.gap <= 10.0, fo.path_of("gap"), "in [0, 10]");
        if (c.fig5.porosity > 0.0) check_medium(c.fig5.porosity, false, c, fo.path_of("porosity"));
    }
    if (const nlohmann::json* f = o.raw("sensitivity")) {
        JsonObject fo(*f, o.path_of("sensitivity"));
        fo.get("porosity", c.sensitivity.porosity);
        fo.get("media", c.sensitivity.media);
        fo.get("droplets", c.sensitivity.droplets);
        fo.get("dt", c.sensitivity.dt);
        std::vector<double> iv(c.sensitivity.path_sample_interval.begin(), c.sensitivity.path_sample_interval.end());
        fo.get("path_sample_interval", iv);
        c.sensitivity.path_sample_interval.clear();
        for (double v : iv) {
            require(v >= 1 && v <= 1e6 && v == std::floor(v), fo.path_of("path_sample_interval"), "integers in [1, 1000000]");
            c.sensitivity.path_sample_interval.push_back(static_cast<int>(v));
        }
        fo.finish();
        require(porosity_ok(c.sensitivity.porosity), fo.path_of("porosity"), "in (0, 1)");
        check_medium(c.sensitivity.porosity, true, c, fo.path_of("porosity"));
        require(c.sensitivity.media >= 0 && c.sensitivity.media <= 10000, fo.path_of("media"), "an integer in [0, 10000] (0: skip)");
        require(c.sensitivity.droplets >= 1 && c.sensitivity.droplets <= 100000, fo.path_of("droplets"), "an integer in [1, 100000]");
        for (double dt : c.sensitivity.dt) {
            SimParams p = c.params;  // each variant must be a valid parameter set (dt range, step limit)
            p.dt = dt;
            try {
                p.validate();
            } catch (const InputError& e) {
                throw InputError(fo.path_of("dt"), "values " + e.problem());
            }
        }
    }
    o.finish();
    return c;
}

nlohmann::json sweep_config_to_json(const SweepConfig& c) {
    nlohmann::json j = {{"schema", kSweepSchema},
            {"porosities", c.porosities},
            {"media", c.media},
            {"droplets", c.droplets},
            {"radius", c.radius},
            {"radius_max", c.radius_max},
            {"seed", c.seed},
            {"params", params_to_json(c.params)},
            {"averaging_chunk", c.averaging_chunk},
            {"fig3", {{"porosity", c.fig3.porosity}, {"droplets", c.fig3.droplets}, {"seed", c.fig3.seed}}},
            {"fig5", {{"porosity", c.fig5.porosity}, {"gap", c.fig5.gap}, {"seed", c.fig5.seed}}},
            {"sensitivity",
             {{"porosity", c.sensitivity.porosity},
              {"media", c.sensitivity.media},
              {"droplets", c.sensitivity.droplets},
              {"dt", c.sensitivity.dt},
              {"path_sample_interval", c.sensitivity.path_sample_interval}}}};
    // Written only when there are variants, so a config without them resolves as before
    // (and resumes the sweeps it wrote).
    if (!c.variants.empty()) {
        nlohmann::json vs = nlohmann::json::array();
        for (const SweepConfig::Variant& v : c.variants) vs.push_back({{"name", v.name}, {"params", params_to_json(v.params)}});
        j["variants"] = vs;
    }
    return j;
}

}  // namespace droptort
