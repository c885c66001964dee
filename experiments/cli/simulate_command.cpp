// droptort simulate: one droplet through a medium from a file or a freshly generated one.
#include <cstdio>
#include <optional>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/json_io.hpp"
#include "core/media_generators.hpp"
#include "core/simulation.hpp"
#include "objectives/tortuosity_objective.hpp"
#include "search/best_file.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/output/file_io.hpp"
#include "experiments/cli/medium_options.hpp"
#include "experiments/output/render.hpp"

namespace droptort {

Command add_simulate_command(CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand("simulate", "Simulate one droplet falling through a medium");
    struct Opts {
        std::string medium_file, params_file, out, png;
        MediumFlags medium;
        double x0 = NAN;
        bool record_path = false;
        bool replay = false;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--medium", o->medium_file, "Medium JSON (droptort.medium/1 or droptort.best/1)");
    o->medium.add_to(*cmd, false);
    cmd->add_option("--x0", o->x0, "Start x of the droplet's centre (default: the middle, W/2)");
    cmd->add_option("--params", o->params_file, "Simulation parameters JSON (missing fields keep defaults)");
    cmd->add_option("--out", o->out, "Result JSON to write (droptort.result/1)");
    cmd->add_option("--png", o->png, "Draw grains, the droplet's path and its final ring to this PNG");
    cmd->add_flag("--path", o->record_path, "Include the centre-of-mass path in the result JSON");
    cmd->add_flag("--replay", o->replay,
                  "With a best.json: also simulate the search objective's stored starts and check its value");
    return [o, &global]() {
        // Everything is read and checked before anything is computed or written.
        Medium m;
        SimParams p;
        std::optional<BestFile> best;  // a search's best.json: its medium, params and objective
        if (!o->medium_file.empty()) {
            if (o->medium.porosity >= 0.0)
                throw InputError("--medium", "give either --medium or --porosity, not both");
            const nlohmann::json j = read_json_file(o->medium_file, "--medium");
            if (schema_of(j) == kBestSchema) {
                best = read_best_file(j, o->medium_file);
                m = best->medium;
                p = best->params;
            } else {
                m = medium_from_json(j, o->medium_file);
            }
        } else {
            if (o->medium.porosity < 0.0) throw InputError("--medium", "give a medium file or --porosity P");
            m = o->medium.generate();
        }
        if (o->replay && !best) throw InputError("--replay", "needs --medium with a search's best.json");
        if (!o->params_file.empty()) p = params_from_json(read_json_file(o->params_file, "--params"), p, o->params_file);
        const double x0 = std::isnan(o->x0) ? 0.5 * m.domain.width : o->x0;
        if (!std::isfinite(x0) || x0 < 0.0 || x0 > m.domain.width)
            throw InputError("--x0", "must be in [0, width]");
        if (!o->out.empty()) prepare_output(o->out, "--out");
        if (!o->png.empty()) prepare_output(o->png, "--png");

        SimOptions opt;
        opt.record_path = o->record_path || !o->png.empty();
        opt.measure_area_ratio = true;
        const double starts[] = {x0};
        std::vector<DropletResult> res = simulate_droplets(m, p, starts, opt);
        const DropletResult& r = res.front();

        std::unique_ptr<PendingFile> json_file, png;
        if (!o->out.empty()) {
            DropletResult stored = r;
            if (!o->record_path) stored.path.clear();
            json_file = std::make_unique<PendingFile>(o->out);
            json_file->write(result_to_json(stored, m.porosity, p).dump(1) + "\n");
        }
        if (!o->png.empty()) {
            png = std::make_unique<PendingFile>(o->png);
            RenderOptions ro;
            char title[160];
            std::snprintf(title, sizeof title, "phi = %.3f   T = %.4f   %s", m.porosity, r.tortuosity,
                          to_string(r.status));
            ro.title = title;
            render_png(png->temp_path().string(), m, res, start_height(m, p), ro);
        }
        if (json_file) json_file->commit();
        if (png) png->commit();
        if (o->replay) {
            // The objective rebuilt from the stored settings (offsets included) must give the
            // stored value bit for bit.
            const TortuosityObjective obj(m, p, best->objective, 0);
            const Evaluation e = obj.evaluate(layout_of(m));
            const bool same = e.value == best->value;
            std::printf("replay of the %s objective's %zu starts: value %.17g, stored %.17g: %s\n",
                        best->objective.kind.c_str(), obj.start_xs().size(), e.value, best->value,
                        same ? "identical" : "DIFFERENT");
            if (!same) return 1;
        }
        if (best && !global.quiet && x0 == 0.5 * m.domain.width)
            std::printf("stored tortuosity %.17g, replayed %.17g: %s\n", best->tortuosity, r.tortuosity,
                        best->tortuosity == r.tortuosity ? "identical" : "DIFFERENT");
        if (!global.quiet) {
            std::printf("%s: T = %.6f, path %.6f, %ld steps (%.4f time units), %zu grains touched, porosity %.4f",
                        to_string(r.status), r.tortuosity, r.path_length, r.steps, r.sim_time,
                        r.touched_grains.size(), m.porosity);
            if (r.reference_area > 0.0)
                std::printf(", S/S0 in [%.3f, %.3f]", r.area_min / r.reference_area, r.area_max / r.reference_area);
            std::printf("\n");
            if (!r.reason.empty()) std::printf("  %s\n", r.reason.c_str());
        }
        return r.status == Status::failed ? 1 : 0;
    };
}

}  // namespace droptort
