// droptort generate: a random medium to a droptort.medium/1 file (docs/formats.md).
#include <cstdio>

#include "core/json_io.hpp"
#include "core/media_generators.hpp"
#include "core/sim_params.hpp"
#include "core/simulation.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/output/file_io.hpp"
#include "experiments/cli/medium_options.hpp"
#include "experiments/output/render.hpp"

namespace droptort {

Command add_generate_command(CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand("generate", "Generate a random medium of disc grains");
    struct Opts {
        MediumFlags medium;
        std::string out, png;
    };
    auto o = std::make_shared<Opts>();
    o->medium.add_to(*cmd, true);
    cmd->add_option("--out", o->out, "Medium JSON to write (droptort.medium/1)")->required();
    cmd->add_option("--png", o->png, "Also draw the medium to this PNG");
    return [o, &global]() {
        o->medium.resolve();  // flag errors before touching the file system
        prepare_output(o->out, "--out");
        if (!o->png.empty()) prepare_output(o->png, "--png");
        const Medium m = o->medium.generate();
        PendingFile json_file(o->out);
        json_file.write(medium_to_json(m).dump(1) + "\n");
        std::unique_ptr<PendingFile> png;
        if (!o->png.empty()) {
            png = std::make_unique<PendingFile>(o->png);
            render_png(png->temp_path().string(), m, {}, start_height(m, SimParams{}));
        }
        json_file.commit();
        if (png) png->commit();
        if (!global.quiet)
            std::printf("%s medium: %zu grains, porosity %.4f measured (%.4f nominal), seed %llu -> %s\n",
                        m.generator.kind.c_str(), m.grains.size(), m.porosity,
                        m.generator.nominal_porosity,
                        static_cast<unsigned long long>(m.generator.seed), o->out.c_str());
        return 0;
    };
}

}  // namespace droptort
