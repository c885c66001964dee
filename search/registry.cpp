// The optimizer registry: every name droptort accepts, with its settings parsed strictly.
#include "core/input_error.hpp"
#include "search/beam_search.hpp"
#include "search/ramp_search.hpp"
#include "core/json_object.hpp"
#include "search/local_search.hpp"
#include "search/map_elites.hpp"
#include "search/nlopt_optimizer.hpp"
#include "search/optimizer.hpp"
#include "search/pagmo_optimizer.hpp"
#include "search/path_guided.hpp"
#include "search/random_search.hpp"

namespace droptort {

std::vector<OptimizerInfo> optimizer_list() {
    std::vector<OptimizerInfo> v = {
        {"local-search", "the paper's local search: perturb all grains, every 10th step one touched grain; accept increases (batch K in parallel)"},
        {"random-search", "baseline: random layouts of the same grains"},
        {"path-guided", "local search whose moves put untouched grains under the droplets' recorded paths (batch K in parallel)"},
        {"ramp-search", "random layouts of the ramps encoding, the best refined over their ramps, then polished path-guided over the grains"},
        {"beam", "constructive beam search: grows the layout top-down, grain by grain under the droplets' paths, then polishes it path-guided"},
        {"map-elites", "MAP-Elites archive over (grains touched, porosity) with path-guided variation; exports the archive"},
    };
    for (const NloptAlgorithmInfo& a : nlopt_algorithms()) v.push_back({"nlopt:" + a.name, "NLopt " + a.description});
    for (const PagmoAlgorithmInfo& a : pagmo_algorithms()) v.push_back({"pagmo:" + a.name, "pagmo " + a.description});
    return v;
}

namespace {

void check_range(bool ok, const std::string& field, const std::string& range) {
    if (!ok) throw InputError(field, "must be " + range);
}

// The variation settings shared by path-guided and map-elites.
void read_path_guided_moves(JsonObject& o, PathGuidedSettings& s) {
    o.get("relocate", s.relocate);
    o.get("moves", s.moves);
    o.get("touched", s.touched);
    o.get("step", s.step);
    o.get("touched_step", s.touched_step);
    o.get("droplet_radius", s.droplet_radius);
    o.get("ahead", s.ahead);
    o.get("path_every", s.path_every);
    check_range(s.relocate >= 0.0 && s.relocate <= 1.0, o.path_of("relocate"), "in [0, 1]");
    check_range(s.moves >= 1 && s.moves <= 1000, o.path_of("moves"), "an integer in [1, 1000]");
    check_range(s.touched >= 0.0 && s.touched <= 1.0 - s.relocate, o.path_of("touched"), "in [0, 1 - relocate]");
    check_range(s.step > 0.0 && s.step <= 1.0, o.path_of("step"), "in (0, 1]");
    check_range(s.touched_step > 0.0 && s.touched_step <= 1.0, o.path_of("touched_step"), "in (0, 1]");
    check_range(s.droplet_radius >= 0.0 && s.droplet_radius <= 1.0, o.path_of("droplet_radius"), "in [0, 1]");
    check_range(s.ahead >= 0.0 && s.ahead <= 10.0, o.path_of("ahead"), "in [0, 10]");
    check_range(s.path_every >= 1 && s.path_every <= 100000, o.path_of("path_every"), "an integer in [1, 100000]");
}

}  // namespace

std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const nlohmann::json& settings) {
    JsonObject o(settings, "optimizer_settings");
    std::unique_ptr<Optimizer> opt;
    if (name == "local-search") {
        LocalSearchSettings s;
        o.get("step", s.step);
        o.get("touched_step", s.touched_step);
        o.get("period", s.period);
        o.get("batch", s.batch);
        check_range(s.step > 0.0 && s.step <= 1.0, o.path_of("step"), "in (0, 1]");
        check_range(s.touched_step > 0.0 && s.touched_step <= 1.0, o.path_of("touched_step"), "in (0, 1]");
        check_range(s.period >= 1 && s.period <= 1000000, o.path_of("period"), "an integer in [1, 1000000]");
        check_range(s.batch >= 1 && s.batch <= 4096, o.path_of("batch"), "an integer in [1, 4096]");
        opt = std::make_unique<LocalSearch>(s);
    } else if (name == "path-guided") {
        PathGuidedSettings s;
        o.get("batch", s.batch);
        check_range(s.batch >= 1 && s.batch <= 4096, o.path_of("batch"), "an integer in [1, 4096]");
        read_path_guided_moves(o, s);
        opt = std::make_unique<PathGuidedSearch>(s);
    } else if (name == "beam") {
        BeamSettings s;
        o.get("beam", s.beam);
        o.get("children", s.children);
        o.get("window", s.window);
        o.get("above", s.above);
        o.get("constructions", s.constructions);
        o.get("overlap", s.overlap);
        o.get("tries", s.tries);
        check_range(s.overlap >= 0.0 && s.overlap <= 2.0, o.path_of("overlap"), "in [0, 2]");
        check_range(s.tries >= 1 && s.tries <= 1000, o.path_of("tries"), "an integer in [1, 1000]");
        o.get("batch", s.polish.batch);
        check_range(s.beam >= 1 && s.beam <= 1024, o.path_of("beam"), "an integer in [1, 1024]");
        check_range(s.children >= 1 && s.children <= 1024, o.path_of("children"), "an integer in [1, 1024]");
        check_range(s.window > 0.0 && s.window <= 10.0, o.path_of("window"), "in (0, 10]");
        check_range(s.above >= 0.0 && s.above <= 10.0, o.path_of("above"), "in [0, 10]");
        check_range(s.constructions >= 0 && s.constructions <= 1000, o.path_of("constructions"), "an integer in [0, 1000]");
        check_range(s.polish.batch >= 1 && s.polish.batch <= 4096, o.path_of("batch"), "an integer in [1, 4096]");
        read_path_guided_moves(o, s.polish);
        opt = std::make_unique<BeamSearch>(s);
    } else if (name == "ramp-search") {
        RampSearchSettings s;
        o.get("max_ramps", s.max_ramps);
        o.get("samples", s.samples);
        o.get("elites", s.elites);
        o.get("refine", s.refine);
        o.get("ramp_step", s.step);
        o.get("patience", s.patience);
        o.get("batch", s.polish.batch);
        check_range(s.max_ramps >= 1 && s.max_ramps <= 64, o.path_of("max_ramps"), "an integer in [1, 64]");
        check_range(s.samples >= 0 && s.samples <= 100000000, o.path_of("samples"), "an integer in [0, 1e8]");
        check_range(s.elites >= 1 && s.elites <= 1000, o.path_of("elites"), "an integer in [1, 1000]");
        check_range(s.refine >= 0 && s.refine <= 100000000, o.path_of("refine"), "an integer in [0, 1e8]");
        check_range(s.step > 0.0 && s.step <= 1.0, o.path_of("ramp_step"), "in (0, 1]");
        check_range(s.patience >= 1 && s.patience <= 1000, o.path_of("patience"), "an integer in [1, 1000]");
        check_range(s.polish.batch >= 1 && s.polish.batch <= 4096, o.path_of("batch"), "an integer in [1, 4096]");
        read_path_guided_moves(o, s.polish);
        opt = std::make_unique<RampSearch>(s);
    } else if (name == "map-elites") {
        MapElitesSettings s;
        s.moves.step = 0.01;
        o.get("batch", s.batch);
        o.get("bins", s.bins);
        o.get("touched_max", s.touched_max);
        o.get("porosity_range", s.porosity_range);
        check_range(s.batch >= 1 && s.batch <= 4096, o.path_of("batch"), "an integer in [1, 4096]");
        check_range(s.bins >= 1 && s.bins <= 1000, o.path_of("bins"), "an integer in [1, 1000]");
        check_range(s.touched_max >= 0 && s.touched_max <= 1000000, o.path_of("touched_max"),
                    "an integer in [0, 1000000] (0: the number of grains)");
        check_range(s.porosity_range > 0.0 && s.porosity_range <= 1.0, o.path_of("porosity_range"), "in (0, 1]");
        read_path_guided_moves(o, s.moves);
        opt = std::make_unique<MapElites>(s);
    } else if (name == "random-search") {
        RandomSearchSettings s;
        o.get("batch", s.batch);
        check_range(s.batch >= 1 && s.batch <= 4096, o.path_of("batch"), "an integer in [1, 4096]");
        opt = std::make_unique<RandomSearch>(s);
    } else if (name.rfind("nlopt:", 0) == 0) {
        NloptSettings s;
        s.algorithm = name.substr(6);
        o.get("starts", s.starts);
        o.get("initial_step", s.initial_step);
        o.get("start_spread", s.start_spread);
        o.get("local_algorithm", s.local_algorithm);
        o.get("local_evaluations", s.local_evaluations);
        o.get("population", s.population);
        try {
            opt = std::make_unique<NloptOptimizer>(s);
        } catch (const InputError& e) {
            throw e.field() == "optimizer" ? e : e.renamed(o.path_of(e.field().c_str()));
        }
    } else if (name.rfind("pagmo:", 0) == 0) {
        opt = make_pagmo_optimizer(name.substr(6), o);
    } else {
        throw InputError("optimizer", "unknown optimizer \"" + name + "\" (droptort optimizers lists them)");
    }
    o.finish();
    return opt;
}

}  // namespace droptort
