#include "experiments/sweep/variant_summary.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "core/json_io.hpp"
#include "core/json_object.hpp"
#include "core/random_stream.hpp"
#include "experiments/sweep/convergence.hpp"
#include "experiments/sweep/fits.hpp"

namespace droptort {

namespace {

// CSV cells: the shortest text that reads back exactly (0.9, not 0.90000000000000002); nan
// where a value is undefined.
struct Cell {
    double v;
};
std::ostream& operator<<(std::ostream& s, Cell c) {
    return s << (std::isfinite(c.v) ? number_text(c.v) : std::string("nan"));
}

double sd_over(const std::vector<double>& v) {
    if (v.size() < 2) return NAN;
    double m = 0, s = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// outcome of (variant, porosity, medium); every one is present in a finished sweep.
struct Index {
    const SweepConfig& c;
    std::vector<const MediumOutcome*> at;
    Index(const SweepConfig& cfg, const std::vector<MediumOutcome>& outs)
        : c(cfg),
          at(static_cast<std::size_t>(cfg.variant_count()) * cfg.porosities.size() * cfg.media,
             nullptr) {
        for (const MediumOutcome& m : outs) at[key(m.variant, m.porosity_index, m.medium)] = &m;
    }
    std::size_t key(int v, int i, int j) const {
        return (static_cast<std::size_t>(v) * c.porosities.size() + static_cast<std::size_t>(i)) *
                   c.media +
               j;
    }
    const MediumOutcome* get(int v, int i, int j) const { return at[key(v, i, j)]; }
    // Per-medium mean T of variant v at porosity i (NaN: no exit, or missing).
    std::vector<double> means(int v, int i) const {
        std::vector<double> out(static_cast<std::size_t>(c.media), NAN);
        for (int j = 0; j < c.media; ++j)
            if (const MediumOutcome* m = get(v, i, j))
                out[static_cast<std::size_t>(j)] = m->mean_t();
        return out;
    }
};

// Same params apart from dt: the variants that make the time-step ladder.
nlohmann::json without_dt(const SimParams& p) {
    nlohmann::json j = params_to_json(p);
    j.erase("dt");
    return j;
}

struct BothExited {
    PairedDifference diff;  // per medium: mean over its droplets that exited in both
    long pairs = 0, only_reference = 0, only_variant = 0;
};

// A variant changes which droplets get stuck; the estimator difference (each side's mean over
// its own exited droplets) is what moves T(phi), this one isolates the droplets both count.
BothExited both_exited(const Index& ix, int v, int i) {
    BothExited r;
    std::vector<double> a, b;
    for (int j = 0; j < ix.c.media; ++j) {
        const MediumOutcome* ref = ix.get(0, i, j);
        const MediumOutcome* var = ix.get(v, i, j);
        if (!ref || !var) continue;
        double s = 0;
        int n = 0;
        for (std::size_t k = 0; k < ref->droplets.size() && k < var->droplets.size(); ++k) {
            const bool er = ref->droplets[k].status == Status::exited,
                       ev = var->droplets[k].status == Status::exited;
            r.only_reference += er && !ev;
            r.only_variant += ev && !er;
            if (er && ev) {
                s += var->droplets[k].tortuosity - ref->droplets[k].tortuosity;
                ++n;
            }
        }
        r.pairs += n;
        if (n) {
            a.push_back(0.0);
            b.push_back(s / n);
        }
    }
    r.diff = paired_difference(a, b);
    return r;
}

// Means over a resample of media (picks[i]: medium indices at porosity i), skipping media
// without exits; the measured porosities are the full sample's (the media are the same in
// every variant).
std::vector<double> resampled_means(const std::vector<std::vector<double>>& means,
                                    const std::vector<std::vector<int>>& picks) {
    std::vector<double> out;
    for (std::size_t i = 0; i < means.size(); ++i) {
        double s = 0;
        int n = 0;
        for (int j : picks[i])
            if (std::isfinite(means[i][static_cast<std::size_t>(j)])) {
                s += means[i][static_cast<std::size_t>(j)];
                ++n;
            }
        out.push_back(n ? s / n : NAN);
    }
    return out;
}

PowerLawFit fit_finite(const std::vector<double>& phi, const std::vector<double>& t) {
    std::vector<double> p, y;
    for (std::size_t i = 0; i < phi.size(); ++i)
        if (std::isfinite(t[i])) {
            p.push_back(phi[i]);
            y.push_back(t[i]);
        }
    if (p.size() < 4) return {};
    return fit_power_law(p, y);
}

nlohmann::json fit_json(const PowerLawFit& f) {
    return {{"a", f.a},
            {"b", f.b},
            {"c", f.c},
            {"se_a", finite_or_null(f.se_a)},
            {"se_b", finite_or_null(f.se_b)},
            {"se_c", finite_or_null(f.se_c)},
            {"rss", f.rss},
            {"converged", f.converged}};
}

}  // namespace

VariantReport summarise_variants(const SweepConfig& c, const std::vector<MediumOutcome>& outcomes,
                                 int replicates) {
    VariantReport rep;
    const Index ix(c, outcomes);
    const int nv = c.variant_count(), ni = static_cast<int>(c.porosities.size());
    std::vector<std::vector<PorosityRow>> rows;
    for (int v = 0; v < nv; ++v) rows.push_back(summarise(c, outcomes, v));
    std::vector<double> phi;
    for (const PorosityRow& r : rows[0]) phi.push_back(r.porosity);

    std::ostringstream media;
    media << "variant,target_porosity,medium,medium_seed,porosity,droplets,exited,stuck,failed,"
             "mean_tortuosity,mean_steps\n";
    std::ostringstream table;
    table
        << "variant,target_porosity,porosity,media,media_with_exits,droplets,exited,stuck,failed,"
           "stuck_fraction,"
           "mean_t,se_t,paired_media,difference,se_difference,both_exited_pairs,both_exited_media,"
           "difference_both_exited,se_difference_both_exited,exited_only_in_reference,exited_only_"
           "in_variant,"
           "mean_steps\n";

    // Bootstrap picks shared by every variant, so fit differences stay paired.
    RandomStream rng(c.seed, 0xf17);
    std::vector<std::vector<std::vector<int>>> picks(static_cast<std::size_t>(replicates));
    for (auto& rp : picks) {
        rp.resize(static_cast<std::size_t>(ni));
        for (auto& p : rp) {
            p.resize(static_cast<std::size_t>(c.media));
            for (int& j : p) j = static_cast<int>(rng.below(static_cast<std::uint64_t>(c.media)));
        }
    }
    std::vector<std::vector<std::vector<double>>> means(static_cast<std::size_t>(nv));
    for (int v = 0; v < nv; ++v)
        for (int i = 0; i < ni; ++i) means[static_cast<std::size_t>(v)].push_back(ix.means(v, i));
    const bool fit = ni >= 5;  // a 3-parameter fit needs a few porosities beyond 3
    std::vector<PowerLawFit> ref_boot;
    PowerLawFit ref_fit;
    if (fit) {
        std::vector<double> t;
        for (const PorosityRow& r : rows[0]) t.push_back(r.mean_t);
        ref_fit = fit_finite(phi, t);
        for (const auto& rp : picks)
            ref_boot.push_back(fit_finite(phi, resampled_means(means[0], rp)));
    }

    nlohmann::json list = nlohmann::json::array();
    for (int v = 0; v < nv; ++v) {
        const SimParams& p = c.params_of(v);
        nlohmann::json per = nlohmann::json::array();
        double point_steps = 0;
        for (int i = 0; i < ni; ++i) {
            const PorosityRow& r = rows[static_cast<std::size_t>(v)][static_cast<std::size_t>(i)];
            long steps = 0;
            for (int j = 0; j < c.media; ++j)
                if (const MediumOutcome* m = ix.get(v, i, j)) {
                    long ms = 0;
                    int stuck = 0, failed = 0;
                    for (const DropletRow& d : m->droplets) {
                        ms += d.steps;
                        stuck += d.status == Status::stuck;
                        failed += d.status == Status::failed;
                    }
                    steps += ms;
                    media << c.name_of(v) << ',' << Cell{c.porosities[static_cast<std::size_t>(i)]}
                          << ',' << j << ',' << m->seed << ',' << Cell{m->porosity} << ','
                          << m->droplets.size() << ',' << m->exited() << ',' << stuck << ','
                          << failed << ',' << Cell{m->mean_t()} << ','
                          << Cell{static_cast<double>(ms) / static_cast<double>(m->droplets.size())}
                          << '\n';
                }
            point_steps += static_cast<double>(steps) * p.np;
            const PairedDifference d =
                paired_difference(means[0][static_cast<std::size_t>(i)],
                                  means[static_cast<std::size_t>(v)][static_cast<std::size_t>(i)]);
            const BothExited b = both_exited(ix, v, i);
            const double mean_steps =
                r.droplets ? static_cast<double>(steps) / static_cast<double>(r.droplets) : NAN;
            const double stuck_fraction =
                r.droplets ? static_cast<double>(r.stuck) / static_cast<double>(r.droplets) : NAN;
            nlohmann::json row = porosity_row_to_json(r, stuck_fraction);
            row.update({{"paired_media", d.pairs},
                        {"difference", finite_or_null(d.mean)},
                        {"se_difference", finite_or_null(d.se)},
                        {"both_exited_pairs", b.pairs},
                        {"both_exited_media", b.diff.pairs},
                        {"difference_both_exited", finite_or_null(b.diff.mean)},
                        {"se_difference_both_exited", finite_or_null(b.diff.se)},
                        {"exited_only_in_reference", b.only_reference},
                        {"exited_only_in_variant", b.only_variant},
                        {"mean_steps", finite_or_null(mean_steps)}});
            per.push_back(std::move(row));
            table << c.name_of(v) << ',' << Cell{r.target} << ',' << Cell{r.porosity} << ','
                  << r.media << ',' << r.media_with_exits << ',' << r.droplets << ',' << r.exited
                  << ',' << r.stuck << ',' << r.failed << ',' << Cell{stuck_fraction} << ','
                  << Cell{r.mean_t} << ',' << Cell{r.se_t} << ',' << d.pairs << ',' << Cell{d.mean}
                  << ',' << Cell{d.se} << ',' << b.pairs << ',' << b.diff.pairs << ','
                  << Cell{b.diff.mean} << ',' << Cell{b.diff.se} << ',' << b.only_reference << ','
                  << b.only_variant << ',' << Cell{mean_steps} << '\n';
        }
        nlohmann::json vj = {{"name", c.name_of(v)},
                             {"params", params_to_json(p)},
                             {"per_porosity", per},
                             {"point_steps", point_steps}};
        if (fit) {
            std::vector<double> t;
            for (const PorosityRow& r : rows[static_cast<std::size_t>(v)]) t.push_back(r.mean_t);
            const PowerLawFit f = fit_finite(phi, t);
            std::vector<double> da, db, dc;
            for (std::size_t k = 0; k < picks.size(); ++k) {
                const PowerLawFit fb =
                    v == 0 ? ref_boot[k]
                           : fit_finite(phi, resampled_means(means[static_cast<std::size_t>(v)],
                                                             picks[k]));
                if (!fb.converged || !ref_boot[k].converged) continue;
                da.push_back(fb.a - ref_boot[k].a);
                db.push_back(fb.b - ref_boot[k].b);
                dc.push_back(fb.c - ref_boot[k].c);
            }
            vj["power_law"] = fit_json(f);
            vj["power_law_difference"] = {{"a", f.a - ref_fit.a},
                                          {"b", f.b - ref_fit.b},
                                          {"c", f.c - ref_fit.c},
                                          {"se_a", finite_or_null(sd_over(da))},
                                          {"se_b", finite_or_null(sd_over(db))},
                                          {"se_c", finite_or_null(sd_over(dc))},
                                          {"replicates", da.size()}};
        }
        list.push_back(vj);
    }

    // The dt ladder: the reference and every variant equal to it but for dt.
    std::map<double, int, std::greater<double>> ladder;  // dt -> variant, coarsest first
    const nlohmann::json base = without_dt(c.params);
    for (int v = 0; v < nv; ++v)
        if (without_dt(c.params_of(v)) == base) ladder.emplace(c.params_of(v).dt, v);
    nlohmann::json rich = nullptr;
    std::ostringstream rc;
    rc << "target_porosity,variant,dt,media,mean_t,se_t,t_minus_limit,se_t_minus_limit,t_minus_"
          "limit_first_order,"
          "se_t_minus_limit_first_order,order,se_order,limit,se_limit,limit_first_order,se_limit_"
          "first_order,"
          "undefined_order_fraction\n";
    bool one_ratio = ladder.size() >= 3;
    std::vector<double> h;
    std::vector<int> vs;
    for (const auto& [dt, v] : ladder) {
        h.push_back(dt);
        vs.push_back(v);
    }
    for (std::size_t k = 2; one_ratio && k < h.size(); ++k)
        one_ratio = std::abs(h[k - 1] / h[k] - h[0] / h[1]) <= 1e-9 * h[0] / h[1];
    if (one_ratio) {
        rich = nlohmann::json::array();
        for (int i = 0; i < ni; ++i) {
            std::vector<std::vector<double>> vals;
            for (int v : vs)
                vals.push_back(means[static_cast<std::size_t>(v)][static_cast<std::size_t>(i)]);
            const RichardsonWithErrors r = richardson_bootstrap(
                h, vals, 1.0, replicates, c.seed + static_cast<std::uint64_t>(i));
            nlohmann::json levels = nlohmann::json::array();
            for (std::size_t l = 0; l < h.size(); ++l) {
                const double ml = r.level_mean[l] - r.estimate.limit,
                             ma = r.level_mean[l] - r.estimate.limit_assumed;
                levels.push_back({{"variant", c.name_of(vs[l])},
                                  {"dt", h[l]},
                                  {"mean_t", finite_or_null(r.level_mean[l])},
                                  {"se_t", finite_or_null(r.level_se[l])},
                                  {"t_minus_limit", finite_or_null(ml)},
                                  {"se_t_minus_limit", finite_or_null(r.se_minus_limit[l])},
                                  {"t_minus_limit_first_order", finite_or_null(ma)},
                                  {"se_t_minus_limit_first_order",
                                   finite_or_null(r.se_minus_limit_assumed[l])}});
                rc << Cell{c.porosities[static_cast<std::size_t>(i)]} << ',' << c.name_of(vs[l])
                   << ',' << Cell{h[l]} << ',' << r.media << ',' << Cell{r.level_mean[l]} << ','
                   << Cell{r.level_se[l]} << ',' << Cell{ml} << ',' << Cell{r.se_minus_limit[l]}
                   << ',' << Cell{ma} << ',' << Cell{r.se_minus_limit_assumed[l]} << ','
                   << Cell{r.estimate.order} << ',' << Cell{r.se_order} << ','
                   << Cell{r.estimate.limit} << ',' << Cell{r.se_limit} << ','
                   << Cell{r.estimate.limit_assumed} << ',' << Cell{r.se_limit_assumed} << ','
                   << Cell{r.undefined_order_fraction} << '\n';
            }
            rich.push_back({{"target_porosity", c.porosities[static_cast<std::size_t>(i)]},
                            {"porosity", phi[static_cast<std::size_t>(i)]},
                            {"media", r.media},
                            {"ratio", r.estimate.ratio},
                            {"order", finite_or_null(r.estimate.order)},
                            {"se_order", finite_or_null(r.se_order)},
                            {"limit", finite_or_null(r.estimate.limit)},
                            {"se_limit", finite_or_null(r.se_limit)},
                            {"limit_first_order", finite_or_null(r.estimate.limit_assumed)},
                            {"se_limit_first_order", finite_or_null(r.se_limit_assumed)},
                            {"undefined_order_fraction", r.undefined_order_fraction},
                            {"levels", levels}});
        }
    }
    rep.summary = {
        {"reference", kReferenceVariant},
        {"pairing",
         "same media and droplet starts in every variant; difference = mean over media of "
         "(variant's per-medium mean T - reference's), each over its own exited droplets, "
         "SE over media; difference_both_exited: only droplets that exited in both"},
        {"bootstrap_replicates", replicates},
        {"list", list},
        {"richardson", rich}};
    rep.table_csv = table.str();
    rep.media_csv = media.str();
    rep.richardson_csv = one_ratio ? rc.str() : std::string();
    return rep;
}

}  // namespace droptort
