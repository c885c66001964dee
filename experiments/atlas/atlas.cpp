#include "experiments/atlas/atlas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/media_generators.hpp"
#include "core/simulation.hpp"
#include "experiments/sweep/sweep.hpp"
#include "search/search_session.hpp"

namespace droptort {

namespace {

using nlohmann::json;

std::string fixed_or_dash(double v, int digits) {
    if (!std::isfinite(v)) return "-";
    char b[40];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}

std::vector<double> numbers(JsonObject& o, const char* key, std::vector<double> fallback, double lo, double hi,
                            bool lo_open) {
    std::vector<double> v = fallback;
    if (!o.get(key, v)) return v;
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!(std::isfinite(v[i]) && (lo_open ? v[i] > lo : v[i] >= lo) && v[i] <= hi))
            throw InputError(o.path_of(key) + "[" + std::to_string(i) + "]",
                             "must be in " + std::string(lo_open ? "(" : "[") + number_text(lo) + ", " +
                                 number_text(hi) + "] (got " + number_text(v[i]) + ")");
    return v;
}

std::vector<std::uint64_t> seeds_of(const json& v, const std::string& path) {
    std::vector<std::uint64_t> s;
    if (v.is_number_integer() || v.is_number_unsigned()) {
        const long n = json_integer(v, path, 1, 1000);
        for (long k = 1; k <= n; ++k) s.push_back(static_cast<std::uint64_t>(k));
        return s;
    }
    if (!v.is_array() || v.empty()) throw InputError(path, "must be a count in [1, 1000] or a non-empty list of seeds");
    for (std::size_t i = 0; i < v.size(); ++i)
        s.push_back(static_cast<std::uint64_t>(json_integer(v[i], path + "[" + std::to_string(i) + "]", 0, 1L << 62)));
    std::set<std::uint64_t> unique(s.begin(), s.end());
    if (unique.size() != s.size()) throw InputError(path, "lists a seed twice");
    return s;
}

bool boundary_walls(const std::string& b, const std::string& path) {
    if (b == "periodic") return false;
    if (b == "walls") return true;
    throw InputError(path, "must be \"periodic\" or \"walls\" (got \"" + b + "\")");
}

// The fields of a search config the atlas sets itself, per run.
constexpr const char* kSetPerRun[] = {"medium", "budget", "seed", "robustness"};

}  // namespace

std::string AtlasCell::id() const {
    char b[96];
    std::snprintf(b, sizeof b, "phi%.2f-r%.3f-%s", porosity, radius, walls ? "walls" : "periodic");
    std::string s = b;
    if (gap > 0.0) {
        std::snprintf(b, sizeof b, "-gap%.2f", gap);
        s += b;
    }
    return s;
}

AtlasConfig atlas_config_from_json(const json& j, const std::string& where) {
    JsonObject o(j, where);
    AtlasConfig c;
    std::string schema;
    if (o.get("schema", schema) && schema != kAtlasSchema)
        throw InputError(o.path_of("schema"), std::string("must be \"") + kAtlasSchema + "\" (got \"" + schema + "\")");
    const auto phis = numbers(o, "porosities", {}, 0.0, 0.99, true);
    const auto radii = numbers(o, "radii", {}, 0.0, 0.5, true);
    const auto gaps = numbers(o, "gaps", {0.0}, 0.0, 2.0, false);
    std::vector<std::string> boundaries = {"periodic"};
    if (const json* b = o.raw("boundaries")) {
        if (!b->is_array() || b->empty()) throw InputError(o.path_of("boundaries"), "must be a non-empty list of \"periodic\", \"walls\"");
        boundaries.clear();
        for (std::size_t i = 0; i < b->size(); ++i) {
            const std::string p = o.path_of("boundaries") + "[" + std::to_string(i) + "]";
            if (!(*b)[i].is_string()) throw InputError(p, "must be \"periodic\" or \"walls\"");
            boundary_walls((*b)[i].get<std::string>(), p);
            boundaries.push_back((*b)[i].get<std::string>());
        }
    }
    std::vector<std::uint64_t> seeds = {1};
    if (const json* s = o.raw("seeds")) seeds = seeds_of(*s, o.path_of("seeds"));
    if (phis.empty() != radii.empty())
        throw InputError(o.path_of(phis.empty() ? "porosities" : "radii"), "the grid needs both porosities and radii");
    std::map<std::string, std::size_t> index;
    auto add = [&](AtlasCell cell, const std::string& path) {
        const auto [it, fresh] = index.emplace(cell.id(), c.cells.size());
        if (fresh) {
            c.cells.push_back(std::move(cell));
            return;
        }
        AtlasCell& have = c.cells[it->second];  // a listed cell that is also in the grid: its seeds join
        for (std::uint64_t s : cell.seeds)
            if (std::find(have.seeds.begin(), have.seeds.end(), s) == have.seeds.end()) have.seeds.push_back(s);
        (void)path;
    };
    for (double g : gaps)
        for (const std::string& b : boundaries)
            for (double r : radii)
                for (double phi : phis) add({phi, r, b == "walls", g, seeds}, "grid");
    if (const json* cells = o.raw("cells")) {
        if (!cells->is_array()) throw InputError(o.path_of("cells"), "must be a list of cells");
        for (std::size_t i = 0; i < cells->size(); ++i) {
            const std::string p = o.path_of("cells") + "[" + std::to_string(i) + "]";
            JsonObject co((*cells)[i], p);
            AtlasCell cell;
            cell.seeds = seeds;
            std::string b = "periodic";
            if (!co.get("porosity", cell.porosity)) throw InputError(co.path_of("porosity"), "is required");
            if (!co.get("radius", cell.radius)) throw InputError(co.path_of("radius"), "is required");
            co.get("boundary", b);
            co.get("gap", cell.gap);
            if (const json* s = co.raw("seeds")) cell.seeds = seeds_of(*s, co.path_of("seeds"));
            co.finish();
            if (!(cell.porosity > 0.0 && cell.porosity <= 0.99))
                throw InputError(co.path_of("porosity"), "must be in (0, 0.99] (got " + number_text(cell.porosity) + ")");
            if (!(cell.radius > 0.0 && cell.radius <= 0.5))
                throw InputError(co.path_of("radius"), "must be in (0, 0.5] (got " + number_text(cell.radius) + ")");
            if (!(cell.gap >= 0.0 && cell.gap <= 2.0))
                throw InputError(co.path_of("gap"), "must be in [0, 2] (got " + number_text(cell.gap) + ")");
            cell.walls = boundary_walls(b, co.path_of("boundary"));
            add(cell, p);
        }
    }
    if (c.cells.empty()) throw InputError(where.empty() ? "cells" : where + ".cells", "the atlas has no cell (give porosities and radii, or cells)");
    if (const json* b = o.raw("budget")) {
        JsonObject bo(*b, o.path_of("budget"));
        c.seconds = 0.0;
        bo.get("evaluations", c.evaluations);
        bo.get("seconds", c.seconds);
        bo.get("cpu_seconds", c.cpu_seconds);
        bo.finish();
        if (c.evaluations < 0 || c.evaluations > 1000000000L)
            throw InputError(bo.path_of("evaluations"), "must be an integer in [0, 1000000000] (0: none)");
        if (!(c.seconds >= 0.0 && c.seconds <= 1e7)) throw InputError(bo.path_of("seconds"), "must be in [0, 1e7] (0: none)");
        if (!(c.cpu_seconds >= 0.0 && c.cpu_seconds <= 1e8))
            throw InputError(bo.path_of("cpu_seconds"), "must be in [0, 1e8] (0: none)");
        if (c.evaluations == 0 && c.seconds == 0.0 && c.cpu_seconds == 0.0)
            throw InputError(o.path_of("budget"), "needs evaluations, seconds or cpu_seconds (a run must end)");
    }
    if (const json* s = o.raw("search")) {
        if (!s->is_object()) throw InputError(o.path_of("search"), "must be a droptort.search/1 object");
        for (const char* k : kSetPerRun)
            if (s->contains(k)) throw InputError(o.path_of("search") + "." + k, "is set by the atlas per run: remove it");
        c.search = *s;
        // Every field checked now, the optimizer's settings against its table too.
        SearchConfig sc = search_config_from_json(c.search, o.path_of("search"));
        try {
            resolve_optimizer_settings(sc);
        } catch (const InputError& e) {
            throw e.renamed(o.path_of("search") + "." + e.field());
        }
    }
    if (const json* h = o.raw("held_out"))
        c.held_out = robustness_settings_from_json(*h, o.path_of("held_out"), c.held_out);
    if (const json* r = o.raw("reference")) {
        JsonObject ro(*r, o.path_of("reference"));
        ro.get("media", c.reference_media);
        ro.get("droplets", c.reference_droplets);
        ro.finish();
        if (c.reference_media < 0 || c.reference_media > 10000)
            throw InputError(ro.path_of("media"), "must be an integer in [0, 10000] (0: no reference)");
        if (c.reference_droplets < 1 || c.reference_droplets > 100000)
            throw InputError(ro.path_of("droplets"), "must be an integer in [1, 100000]");
    }
    o.get("medium_seed", c.medium_seed);
    if (const json* d = o.raw("domain")) {
        JsonObject dom(*d, o.path_of("domain"));
        dom.get("width", c.width);
        dom.get("height", c.height);
        dom.finish();
        for (const auto& [k, v] : {std::pair{"width", c.width}, std::pair{"height", c.height}})
            if (!(v > 0.0 && v <= 100.0)) throw InputError(dom.path_of(k), "must be in (0, 100]");
    }
    o.finish();
    return c;
}

json atlas_config_to_json(const AtlasConfig& c) {
    json cells = json::array();
    for (const AtlasCell& cell : c.cells)
        cells.push_back({{"porosity", cell.porosity},
                         {"radius", cell.radius},
                         {"boundary", cell.walls ? "walls" : "periodic"},
                         {"gap", cell.gap},
                         {"seeds", cell.seeds}});
    json j = {{"schema", kAtlasSchema},
              {"cells", cells},
              {"budget", {{"evaluations", c.evaluations}, {"seconds", c.seconds}}},
              {"search", c.search},
              {"held_out", robustness_settings_to_json(c.held_out)},
              {"reference", {{"media", c.reference_media}, {"droplets", c.reference_droplets}}},
              {"medium_seed", c.medium_seed},
              {"domain", {{"width", c.width}, {"height", c.height}}}};
    if (c.cpu_seconds > 0.0) j["budget"]["cpu_seconds"] = c.cpu_seconds;  // only when set: older atlases read as before
    return j;
}

namespace {

MediumSpec cell_spec(const AtlasConfig& c, const AtlasCell& cell, std::uint64_t seed) {
    MediumSpec s;
    s.domain.width = c.width;
    s.domain.height = c.height;
    s.domain.periodic_x = !cell.walls;
    s.porosity = cell.porosity;
    s.radius = cell.radius;
    s.overlapping = cell.gap <= 0.0;
    if (cell.gap > 0.0) s.gap_factor = cell.gap;
    s.seed = seed;
    return s;
}

}  // namespace

Medium atlas_medium(const AtlasConfig& c, const AtlasCell& cell) {
    try {
        return generate_medium(cell_spec(c, cell, c.medium_seed));
    } catch (const InputError& e) {
        throw InputError("cell " + cell.id(), e.problem());
    }
}

SearchConfig atlas_search_config(const AtlasConfig& c, const AtlasCell& cell, std::uint64_t seed) {
    SearchConfig s = search_config_from_json(c.search, "search");
    s.medium = nullptr;  // the caller gives the cell's medium
    s.evaluations = c.evaluations > 0 ? c.evaluations : kUnlimitedEvaluations;
    s.evaluations_given = c.evaluations > 0;
    s.seconds = c.seconds;
    s.cpu_seconds = c.cpu_seconds;
    s.robustness = c.held_out;
    s.seed = seed;
    if (cell.gap > 0.0) s.objective.min_gap = cell.gap * cell.radius;
    return s;
}

double t_chain(const Medium& start, double porosity_tolerance, double min_gap) {
    if (start.grains.empty()) return 1.0;
    double r = 0.0;
    for (const Grain& g : start.grains) r += g.r;
    r /= static_cast<double>(start.grains.size());
    const double W = start.domain.width, H = start.domain.height;
    const double floor = start.porosity - porosity_tolerance;
    const double visible =
        std::min(static_cast<double>(start.grains.size()), (1.0 - floor) * W * H / (std::numbers::pi * r * r));
    const double L = (2.0 * r + min_gap) * visible;
    return std::sqrt(L * L + H * H) / H;
}

CellReference atlas_reference(const AtlasConfig& c, std::size_t cell_index) {
    const AtlasCell& cell = c.cells.at(cell_index);
    const SearchConfig sc = atlas_search_config(c, cell, 0);
    CellReference r;
    r.cell = cell_index;
    std::vector<double> means;
    double porosity = 0.0;
    for (int m = 0; m < c.reference_media; ++m) {
        // Seeds of their own, unrelated to the start medium's (the sweep's mixing).
        const std::uint64_t seed = medium_seed(c.medium_seed + 7919, static_cast<int>(cell_index), m);
        const Medium medium = generate_medium(cell_spec(c, cell, seed));
        porosity += medium.porosity;
        const auto xs = droplet_starts(seed, c.reference_droplets, medium.domain.width);
        double sum = 0.0;
        int exited = 0;
        for (const DropletResult& d : simulate_droplets(medium, sc.params, xs)) {
            ++r.droplets;
            if (d.status == Status::exited) {
                sum += d.tortuosity;
                ++exited;
            } else if (d.status == Status::stuck) {
                ++r.stuck;
            } else {
                ++r.failed;
            }
        }
        ++r.media;
        if (exited > 0) means.push_back(sum / exited);
    }
    r.media_with_exits = static_cast<int>(means.size());
    r.porosity = r.media > 0 ? porosity / r.media : NAN;
    r.mean_t = r.se_t = NAN;
    if (!means.empty()) {
        double s = 0.0;
        for (double v : means) s += v;
        r.mean_t = s / static_cast<double>(means.size());
        double var = 0.0;
        for (double v : means) var += (v - r.mean_t) * (v - r.mean_t);
        r.se_t = means.size() > 1 ? std::sqrt(var / static_cast<double>(means.size() - 1) / static_cast<double>(means.size())) : NAN;
    }
    return r;
}

AtlasRun atlas_run(const AtlasConfig& c, std::size_t cell_index, std::uint64_t seed, Progress* progress) {
    const AtlasCell& cell = c.cells.at(cell_index);
    const SearchConfig sc = atlas_search_config(c, cell, seed);
    const Medium start = atlas_medium(c, cell);
    SearchSession session(sc, start);
    if (progress) session.count_into(progress);
    const SearchOutcome o = session.run();
    if (o.error) std::rethrow_exception(o.error);
    AtlasRun r;
    r.cell = cell_index;
    r.seed = seed;
    r.best = session.best_json(o);
    r.best["found"] = o.best.has_value();
    r.grains = static_cast<int>(start.grains.size());
    r.start_porosity = o.start_porosity;
    r.t_chain = t_chain(start, sc.objective.porosity_tolerance, sc.objective.min_gap);
    return r;
}

json atlas_run_to_json(const AtlasRun& r) {
    return {{"kind", "run"},        {"cell", r.cell},   {"seed", r.seed},
            {"t_chain", r.t_chain}, {"grains", r.grains}, {"start_porosity", r.start_porosity},
            {"best", r.best}};
}

AtlasRun atlas_run_from_json(const json& j, const std::string& where) {
    JsonObject o(j, where);
    AtlasRun r;
    std::string kind;
    o.get("kind", kind);
    if (kind != "run") throw InputError(o.path_of("kind"), "must be \"run\"");
    long cell = 0;
    o.get("cell", cell);
    r.cell = static_cast<std::size_t>(cell);
    o.get("seed", r.seed);
    o.get("t_chain", r.t_chain);
    o.get("grains", r.grains);
    o.get("start_porosity", r.start_porosity);
    r.best = o.need("best");
    if (!r.best.is_object() || !r.best.contains("robustness"))
        throw InputError(o.path_of("best"), "must be a droptort.best/1 document");
    o.finish();
    return r;
}

json atlas_reference_to_json(const CellReference& r) {
    return {{"kind", "reference"},
            {"cell", r.cell},
            {"media", r.media},
            {"media_with_exits", r.media_with_exits},
            {"droplets", r.droplets},
            {"stuck", r.stuck},
            {"failed", r.failed},
            {"mean_t", finite_or_null(r.mean_t)},
            {"se_t", finite_or_null(r.se_t)},
            {"porosity", finite_or_null(r.porosity)}};
}

CellReference atlas_reference_from_json(const json& j, const std::string& where) {
    JsonObject o(j, where);
    CellReference r;
    std::string kind;
    o.get("kind", kind);
    if (kind != "reference") throw InputError(o.path_of("kind"), "must be \"reference\"");
    long cell = 0;
    o.get("cell", cell);
    r.cell = static_cast<std::size_t>(cell);
    o.get("media", r.media);
    o.get("media_with_exits", r.media_with_exits);
    o.get("droplets", r.droplets);
    o.get("stuck", r.stuck);
    o.get("failed", r.failed);
    r.mean_t = number_or_nan(o.need("mean_t"));
    r.se_t = number_or_nan(o.need("se_t"));
    r.porosity = number_or_nan(o.need("porosity"));
    o.finish();
    return r;
}

namespace {

// A run's held-out level by name ("1e-3" style epsilon, or "inlet").
const json* level_of(const json& best, bool inlet, double epsilon) {
    for (const json& l : best["robustness"]) {
        const bool is_inlet = l.value("level", "epsilon") == "inlet";
        if (inlet ? is_inlet : (!is_inlet && l["epsilon"].get<double>() == epsilon)) return &l;
    }
    return nullptr;
}

double median(std::vector<double> v) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

AtlasOutputs atlas_outputs(const AtlasConfig& c, const std::vector<AtlasRun>& runs,
                           const std::vector<CellReference>& references) {
    const double eps = c.held_out.epsilons.empty() ? NAN : *std::max_element(c.held_out.epsilons.begin(), c.held_out.epsilons.end());
    std::map<std::size_t, const CellReference*> ref;
    for (const CellReference& r : references) ref[r.cell] = &r;
    std::vector<const AtlasRun*> order;
    for (const AtlasRun& r : runs) order.push_back(&r);
    std::sort(order.begin(), order.end(), [](const AtlasRun* a, const AtlasRun* b) {
        return a->cell != b->cell ? a->cell < b->cell : a->seed < b->seed;
    });
    std::ostringstream csv, md;
    csv << "cell,porosity,radius,boundary,gap,grains,start_porosity,seed,found,evaluations,wall_seconds,"
           "heldout_mean,heldout_stuck,inlet_mean,inlet_stuck,t_chain,heldout_over_t_chain,random_mean_t,random_se_t,"
           "random_stuck_fraction\n";
    json cells = json::array();
    std::map<std::size_t, std::vector<const AtlasRun*>> by_cell;
    for (const AtlasRun* r : order) by_cell[r->cell].push_back(r);
    auto g17 = [](double v) {
        char b[40];
        std::snprintf(b, sizeof b, "%.17g", v);
        return std::string(std::isfinite(v) ? b : "");
    };
    for (const AtlasRun* r : order) {
        const AtlasCell& cell = c.cells[r->cell];
        const json* e = level_of(r->best, false, eps);
        const json* in = level_of(r->best, true, 0.0);
        const CellReference* rf = ref.count(r->cell) ? ref[r->cell] : nullptr;
        const double he = e ? e->at("mean").get<double>() : NAN, hs = e ? e->at("stuck_fraction").get<double>() : NAN;
        const double ie = in ? in->at("mean").get<double>() : NAN, is = in ? in->at("stuck_fraction").get<double>() : NAN;
        csv << cell.id() << "," << g17(cell.porosity) << "," << g17(cell.radius) << "," << (cell.walls ? "walls" : "periodic")
            << "," << g17(cell.gap) << "," << r->grains << "," << g17(r->start_porosity) << "," << r->seed << ","
            << (r->best.value("found", true) ? 1 : 0) << "," << r->best["evaluations"].get<long>() << ","
            << fixed_or_dash(r->best["wall_seconds"].get<double>(), 1) << "," << g17(he) << "," << g17(hs) << "," << g17(ie) << ","
            << g17(is) << "," << g17(r->t_chain) << "," << g17(he / r->t_chain) << "," << g17(rf ? rf->mean_t : NAN) << ","
            << g17(rf ? rf->se_t : NAN) << ","
            << g17(rf && rf->droplets ? static_cast<double>(rf->stuck) / static_cast<double>(rf->droplets) : NAN) << "\n";
    }
    md << "| cell | grains | T_chain | random media T | held-out T, eps " << fixed_or_dash(eps, 3) << " (median over seeds) | stuck | "
       << "across the inlet | stuck | T / T_chain | seeds |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [index, rs] : by_cell) {
        const AtlasCell& cell = c.cells[index];
        std::vector<double> he, hs, ie, is;
        for (const AtlasRun* r : rs) {
            if (const json* e = level_of(r->best, false, eps)) {
                he.push_back(e->at("mean").get<double>());
                hs.push_back(e->at("stuck_fraction").get<double>());
            }
            if (const json* in = level_of(r->best, true, 0.0)) {
                ie.push_back(in->at("mean").get<double>());
                is.push_back(in->at("stuck_fraction").get<double>());
            }
        }
        const CellReference* rf = ref.count(index) ? ref[index] : nullptr;
        const double tc = rs.front()->t_chain;
        md << "| " << cell.id() << " | " << rs.front()->grains << " | " << fixed_or_dash(tc, 3) << " | "
           << (rf ? fixed_or_dash(rf->mean_t, 3) : "-") << " | " << fixed_or_dash(median(he), 3) << " | "
           << fixed_or_dash(100.0 * median(hs), 0) << "% | " << fixed_or_dash(median(ie), 3) << " | " << fixed_or_dash(100.0 * median(is), 0)
           << "% | " << fixed_or_dash(median(he) / tc, 2) << " | " << rs.size() << " |\n";
        json seeds = json::array();
        for (const AtlasRun* r : rs) seeds.push_back(r->seed);
        cells.push_back({{"cell", cell.id()},
                         {"porosity", cell.porosity},
                         {"radius", cell.radius},
                         {"boundary", cell.walls ? "walls" : "periodic"},
                         {"gap", cell.gap},
                         {"grains", rs.front()->grains},
                         {"t_chain", tc},
                         {"seeds", seeds},
                         {"heldout_median", finite_or_null(median(he))},
                         {"heldout_stuck_median", finite_or_null(median(hs))},
                         {"inlet_median", finite_or_null(median(ie))},
                         {"inlet_stuck_median", finite_or_null(median(is))},
                         {"random_mean_t", finite_or_null(rf ? rf->mean_t : NAN)},
                         {"random_se_t", finite_or_null(rf ? rf->se_t : NAN)}});
    }
    std::size_t planned = 0;
    for (const AtlasCell& cell : c.cells) planned += cell.seeds.size();
    // The tables are rewritten as runs finish: say so while some are still to come.
    if (runs.size() < planned)
        md << "\n*" << runs.size() << " of " << planned << " runs finished: the atlas is running or was interrupted.*\n";
    AtlasOutputs out;
    out.csv = csv.str();
    out.markdown = md.str();
    out.summary = {{"schema", "droptort.atlas-summary/1"},
                   {"epsilon", finite_or_null(eps)},
                   {"runs_finished", runs.size()},
                   {"runs_planned", planned},
                   {"cells", cells}};
    return out;
}

}  // namespace droptort
