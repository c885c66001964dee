#include "experiments/sweep/sweep.hpp"

#include <cmath>
#include <limits>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/media_generators.hpp"
#include "core/random_stream.hpp"
#include "core/simulation.hpp"
#include "experiments/output/file_io.hpp"

namespace droptort {

double MediumOutcome::mean_t() const {
    double s = 0;
    int n = 0;
    for (const DropletRow& d : droplets)
        if (d.status == Status::exited) {
            s += d.tortuosity;
            ++n;
        }
    return n ? s / n : NAN;
}

int MediumOutcome::exited() const {
    int n = 0;
    for (const DropletRow& d : droplets) n += d.status == Status::exited;
    return n;
}

std::uint64_t medium_seed(std::uint64_t seed, int i, int j) {
    // splitmix64 of (seed, i, j)
    std::uint64_t z = seed * 0x9e3779b97f4a7c15ull + static_cast<std::uint64_t>(i) * 0xbf58476d1ce4e5b9ull +
                      static_cast<std::uint64_t>(j) * 0x94d049bb133111ebull + 0x632be59bd9b4e019ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

std::vector<double> droplet_starts(std::uint64_t mseed, int n, double width) {
    RandomStream rng(mseed, 1);
    std::vector<double> x(static_cast<std::size_t>(n));
    for (double& v : x) v = rng.uniform(0.0, width);
    return x;
}

MediumOutcome run_medium(const SweepConfig& c, int v, int i, int j, double reference_area) {
    MediumOutcome out;
    out.variant = v;
    out.porosity_index = i;
    out.medium = j;
    out.seed = medium_seed(c.seed, i, j);
    MediumSpec spec;
    spec.porosity = c.porosities[static_cast<std::size_t>(i)];
    spec.radius = c.radius;
    spec.radius_max = c.radius_max;
    spec.seed = out.seed;
    const Medium m = generate_medium(spec);
    out.porosity = m.porosity;
    out.nominal = m.generator.nominal_porosity;
    out.grains = static_cast<int>(m.grains.size());
    SimOptions opt;
    opt.reference_area = reference_area;
    const auto drops = simulate_droplets(m, c.params_of(v), droplet_starts(out.seed, c.droplets, m.domain.width), opt);
    for (const DropletResult& d : drops)
        out.droplets.push_back({d.x0, d.tortuosity, d.path_length, d.sim_time, d.area_min, d.area_max, d.steps,
                                static_cast<int>(d.touched_grains.size()), d.status});
    return out;
}

nlohmann::json outcome_to_json(const MediumOutcome& m) {
    nlohmann::json d = nlohmann::json::array();
    for (const DropletRow& r : m.droplets)
        d.push_back({to_string(r.status), r.x0, std::isfinite(r.tortuosity) ? nlohmann::json(r.tortuosity) : nlohmann::json(nullptr),
                     r.path_length, r.sim_time, r.area_min, r.area_max, r.steps, r.touched});
    nlohmann::json j = {{"i", m.porosity_index}, {"j", m.medium},   {"seed", m.seed},    {"porosity", m.porosity},
                        {"nominal", m.nominal},  {"grains", m.grains}, {"droplets", d}};
    if (m.variant != 0) j["v"] = m.variant;  // absent for the reference: old checkpoints read unchanged
    return j;
}

namespace {

Status status_of(const nlohmann::json& v, const std::string& path) {
    if (v.is_string()) {
        const std::string st = v.get<std::string>();
        if (st == "exited") return Status::exited;
        if (st == "stuck") return Status::stuck;
        if (st == "failed") return Status::failed;
    }
    throw InputError(path, "must be \"exited\", \"stuck\" or \"failed\"");
}

}  // namespace

MediumOutcome outcome_from_json(const nlohmann::json& j, const std::string& where) {
    JsonObject o(j, where);
    MediumOutcome m;
    o.get("v", m.variant);
    o.get("i", m.porosity_index);
    o.get("j", m.medium);
    o.get("seed", m.seed);
    o.get("porosity", m.porosity);
    o.get("nominal", m.nominal);
    o.get("grains", m.grains);
    const nlohmann::json& rows = o.need("droplets");
    const std::string dp = o.path_of("droplets");
    if (!rows.is_array()) throw InputError(dp, "must be an array of droplet rows");
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const nlohmann::json& r = rows[k];
        const std::string at = dp + "[" + std::to_string(k) + "]";
        if (!r.is_array() || r.size() != 9) throw InputError(at, "must be an array of 9 values");
        auto at_i = [&](int c) { return at + "[" + std::to_string(c) + "]"; };
        DropletRow d;
        d.status = status_of(r[0], at_i(0));
        d.x0 = json_double(r[1], at_i(1));
        d.tortuosity = r[2].is_null() ? NAN : json_double(r[2], at_i(2));
        d.path_length = json_double(r[3], at_i(3));
        d.sim_time = json_double(r[4], at_i(4));
        d.area_min = json_double(r[5], at_i(5));
        d.area_max = json_double(r[6], at_i(6));
        d.steps = json_integer(r[7], at_i(7), 0, std::numeric_limits<long>::max());
        d.touched = static_cast<int>(json_integer(r[8], at_i(8), 0, std::numeric_limits<int>::max()));
        m.droplets.push_back(d);
    }
    o.finish();
    return m;
}

std::vector<MediumOutcome> read_sweep_checkpoint(const SweepConfig& c, const std::filesystem::path& file) {
    std::vector<MediumOutcome> out;
    const std::size_t per_variant = c.porosities.size() * static_cast<std::size_t>(c.media);
    std::vector<char> seen(per_variant * static_cast<std::size_t>(c.variant_count()), 0);
    const auto lines = read_json_lines_truncating(file);
    for (std::size_t n = 0; n < lines.size(); ++n) {
        const std::string where = file.string() + ":" + std::to_string(n + 1);
        MediumOutcome m = outcome_from_json(lines[n], where);
        // A hand-edited line must still be one of this config's tasks, once, complete.
        if (m.variant < 0 || m.variant >= c.variant_count())
            throw InputError(where + ".v", "must be a variant index in [0, " + std::to_string(c.variant_count() - 1) + "]");
        if (m.porosity_index < 0 || m.porosity_index >= static_cast<int>(c.porosities.size()))
            throw InputError(where + ".i", "must be a porosity index in [0, " + std::to_string(c.porosities.size() - 1) + "]");
        if (m.medium < 0 || m.medium >= c.media)
            throw InputError(where + ".j", "must be a medium index in [0, " + std::to_string(c.media - 1) + "]");
        if (static_cast<int>(m.droplets.size()) != c.droplets)
            throw InputError(where + ".droplets", "must hold the config's " + std::to_string(c.droplets) + " droplets");
        char& s = seen[static_cast<std::size_t>(m.variant) * per_variant +
                       static_cast<std::size_t>(m.porosity_index) * static_cast<std::size_t>(c.media) +
                       static_cast<std::size_t>(m.medium)];
        if (s) throw InputError(where, "repeats medium (" + (m.variant ? "v " + std::to_string(m.variant) + ", " : std::string()) +
                                           "i " + std::to_string(m.porosity_index) + ", j " + std::to_string(m.medium) + ")");
        s = 1;
        out.push_back(std::move(m));
    }
    return out;
}

std::vector<PorosityRow> summarise(const SweepConfig& c, const std::vector<MediumOutcome>& outcomes, int variant) {
    std::vector<PorosityRow> rows(c.porosities.size());
    std::vector<std::vector<double>> means(c.porosities.size());
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].target = c.porosities[i];
    for (const MediumOutcome& m : outcomes) {
        if (m.variant != variant) continue;
        PorosityRow& r = rows[static_cast<std::size_t>(m.porosity_index)];
        r.media += 1;
        r.porosity += m.porosity;
        for (const DropletRow& d : m.droplets) {
            r.droplets += 1;
            r.exited += d.status == Status::exited;
            r.stuck += d.status == Status::stuck;
            r.failed += d.status == Status::failed;
        }
        const double t = m.mean_t();
        if (std::isfinite(t)) means[static_cast<std::size_t>(m.porosity_index)].push_back(t);
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
        PorosityRow& r = rows[i];
        if (r.media) r.porosity /= r.media;
        const auto& v = means[i];
        r.media_with_exits = static_cast<int>(v.size());
        if (v.empty()) {
            r.mean_t = r.se_t = NAN;
            continue;
        }
        double s = 0;
        for (double t : v) s += t;
        r.mean_t = s / static_cast<double>(v.size());
        double var = 0;
        for (double t : v) var += (t - r.mean_t) * (t - r.mean_t);
        r.se_t = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1) / static_cast<double>(v.size())) : NAN;
    }
    return rows;
}

nlohmann::json porosity_row_to_json(const PorosityRow& r, double stuck_fraction) {
    return {{"target_porosity", r.target},
            {"porosity", r.porosity},
            {"media", r.media},
            {"media_with_exits", r.media_with_exits},
            {"droplets", r.droplets},
            {"exited", r.exited},
            {"stuck", r.stuck},
            {"failed", r.failed},
            {"stuck_fraction", finite_or_null(stuck_fraction)},
            {"mean_tortuosity", finite_or_null(r.mean_t)},
            {"se_tortuosity", finite_or_null(r.se_t)}};
}

}  // namespace droptort
