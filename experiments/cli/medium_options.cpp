#include "experiments/cli/medium_options.hpp"

#include "core/input_error.hpp"

namespace droptort {

void MediumFlags::add_to(CLI::App& cmd, bool generate) {
    cmd.add_option("--porosity", porosity, "Target porosity in (0,1)");
    if (generate) cmd.add_option("--count", count, "Number of grains instead of a target porosity");
    cmd.add_option("--radius", spec.radius, "Grain radius (lower end with --radius-max)")->capture_default_str();
    cmd.add_option("--radius-max", spec.radius_max, "Radii uniform in [radius, radius-max]");
    cmd.add_flag("--non-overlapping", non_overlapping,
                 "Random sequential addition with a minimum surface gap (default: overlapping discs)");
    cmd.add_option("--gap", spec.gap_factor, "Minimum surface gap of non-overlapping grains, in radii")
        ->capture_default_str();
    cmd.add_option("--width", spec.domain.width, "Domain width")->capture_default_str();
    cmd.add_option("--height", spec.domain.height, "Domain height")->capture_default_str();
    cmd.add_flag("--walls", walls, "Solid side walls instead of periodic x");
    cmd.add_option("--seed", spec.seed, "Random seed of the medium")->capture_default_str();
}

namespace {

InputError as_flag(const InputError& e) {
    std::string flag = "--" + e.field();
    for (char& c : flag) c = c == '_' ? '-' : c;
    return e.renamed(flag);
}

}  // namespace

MediumSpec MediumFlags::resolve() const {
    MediumSpec s = spec;
    s.overlapping = !non_overlapping;
    s.domain.periodic_x = !walls;
    if (count >= 0 && porosity >= 0.0) throw InputError("--count", "give either --porosity or --count, not both");
    if (count >= 0) {
        s.grain_count = count;
    } else {
        if (porosity < 0.0) throw InputError("--porosity", "is required (a value in (0, 1)), or give --count");
        s.porosity = porosity;
    }
    try {
        s.validate();
    } catch (const InputError& e) {
        throw as_flag(e);
    }
    return s;
}

Medium MediumFlags::generate() const {
    const MediumSpec s = resolve();
    try {
        return generate_medium(s);
    } catch (const InputError& e) {
        throw as_flag(e);
    }
}

}  // namespace droptort
