#include "experiments/sweep.hpp"

#include <cmath>

#include "core/json_object.hpp"
#include "core/media_generators.hpp"
#include "core/random_stream.hpp"
#include "core/simulation.hpp"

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

MediumOutcome run_medium(const SweepConfig& c, int i, int j, double reference_area) {
    MediumOutcome out;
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
    const auto drops = simulate_droplets(m, c.params, droplet_starts(out.seed, c.droplets, m.domain.width), opt);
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
    return {{"i", m.porosity_index}, {"j", m.medium},   {"seed", m.seed},    {"porosity", m.porosity},
            {"nominal", m.nominal},  {"grains", m.grains}, {"droplets", d}};
}

MediumOutcome outcome_from_json(const nlohmann::json& j, const std::string& where) {
    JsonObject o(j, where);
    MediumOutcome m;
    o.get("i", m.porosity_index);
    o.get("j", m.medium);
    o.get("seed", m.seed);
    o.get("porosity", m.porosity);
    o.get("nominal", m.nominal);
    o.get("grains", m.grains);
    for (const auto& r : o.need("droplets")) {
        DropletRow d;
        const std::string st = r.at(0).get<std::string>();
        d.status = st == "exited" ? Status::exited : st == "stuck" ? Status::stuck : Status::failed;
        d.x0 = r.at(1).get<double>();
        d.tortuosity = r.at(2).is_null() ? NAN : r.at(2).get<double>();
        d.path_length = r.at(3).get<double>();
        d.sim_time = r.at(4).get<double>();
        d.area_min = r.at(5).get<double>();
        d.area_max = r.at(6).get<double>();
        d.steps = r.at(7).get<long>();
        d.touched = r.at(8).get<int>();
        m.droplets.push_back(d);
    }
    o.finish();
    return m;
}

std::vector<PorosityRow> summarise(const SweepConfig& c, const std::vector<MediumOutcome>& outcomes) {
    std::vector<PorosityRow> rows(c.porosities.size());
    std::vector<std::vector<double>> means(c.porosities.size());
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].target = c.porosities[i];
    for (const MediumOutcome& m : outcomes) {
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

}  // namespace droptort
