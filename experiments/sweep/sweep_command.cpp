// droptort sweep: the paper's T(phi) protocol and figures from one config (docs/model.md#measurements, #numbers-to-compare-against).
// Writes DIR/summary.json, fig4/{droplets,media}.csv, fig7/averages.csv, fig3/occupancy.png,
// fig5/area.csv and sensitivity/paired.csv, and with paired variants variants/{table,media,
// richardson}.csv; resumes from DIR/checkpoint.jsonl.
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <sstream>

#include "core/input_error.hpp"
#include "core/json_object.hpp"
#include "core/media_generators.hpp"
#include "core/simulation.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/ctrl_c.hpp"
#include "experiments/cli/progress_line.hpp"
#include "experiments/mpi/mpi_session.hpp"
#include "experiments/mpi/work_farm.hpp"
#include "experiments/output/file_io.hpp"
#include "experiments/output/render.hpp"
#include "experiments/sweep/fits.hpp"
#include "experiments/sweep/sweep.hpp"
#include "experiments/sweep/sweep_config.hpp"
#include "experiments/sweep/variant_summary.hpp"

namespace droptort {

namespace fs = std::filesystem;

namespace {

std::string droplets_csv(const SweepConfig& c, const std::vector<MediumOutcome>& outs, double s0) {
    std::ostringstream s;
    s.precision(17);
    s << "target_porosity,medium,medium_seed,porosity,droplet,x0,status,tortuosity,path_length,steps,sim_time,"
         "touched_grains,area_ratio_min,area_ratio_max\n";
    for (const MediumOutcome& m : outs)
        for (std::size_t k = 0; k < m.droplets.size(); ++k) {
            const DropletRow& d = m.droplets[k];
            s << c.porosities[static_cast<std::size_t>(m.porosity_index)] << ',' << m.medium << ',' << m.seed << ','
              << m.porosity << ',' << k << ',' << d.x0 << ',' << to_string(d.status) << ',' << d.tortuosity << ','
              << d.path_length << ',' << d.steps << ',' << d.sim_time << ',' << d.touched << ',' << d.area_min / s0
              << ',' << d.area_max / s0 << '\n';
        }
    return s.str();
}

std::string media_csv(const SweepConfig& c, const std::vector<MediumOutcome>& outs) {
    std::ostringstream s;
    s.precision(17);
    s << "target_porosity,medium,medium_seed,grains,porosity,nominal_porosity,droplets,exited,stuck,failed,mean_tortuosity\n";
    for (const MediumOutcome& m : outs) {
        int stuck = 0, failed = 0;
        for (const DropletRow& d : m.droplets) {
            stuck += d.status == Status::stuck;
            failed += d.status == Status::failed;
        }
        s << c.porosities[static_cast<std::size_t>(m.porosity_index)] << ',' << m.medium << ',' << m.seed << ','
          << m.grains << ',' << m.porosity << ',' << m.nominal << ',' << m.droplets.size() << ',' << m.exited() << ','
          << stuck << ',' << failed << ',' << m.mean_t() << '\n';
    }
    return s.str();
}

// Fig. 5: one droplet through a non-overlapping medium, S(t)/S0 and the Bond number per step.
nlohmann::json fig5(const SweepConfig& c, const fs::path& out, const EquilibriumRing& eq, double rho_g_l2) {
    MediumSpec spec;
    spec.overlapping = false;
    spec.porosity = c.fig5.porosity;
    spec.gap_factor = c.fig5.gap;
    spec.radius = c.radius;
    spec.seed = c.fig5.seed;
    const Medium m = generate_medium(spec);
    SimOptions o;
    o.record_area_every = 1;
    o.record_after_exit = 0.01;
    o.reference_area = eq.area;
    // The first start (middle, then shifted) whose droplet crosses the whole medium.
    DropletResult r;
    double x0 = 0.5;
    for (int k = 0; k < 20; ++k) {
        x0 = 0.5 + 0.037 * k - std::floor(0.5 + 0.037 * k);
        const double xs[] = {x0};
        r = simulate_droplets(m, c.params, xs, o).front();
        if (r.status == Status::exited) break;
    }
    std::ostringstream s;
    s.precision(10);
    s << "t,y_com,area_ratio,tension,bond\n";
    double t_in = NAN, t_out = NAN, bo_min = INFINITY, bo_max = 0;
    for (const AreaSample& a : r.area) {
        const double bo = a.tension > 0 ? rho_g_l2 / a.tension : INFINITY;
        s << a.t << ',' << a.y_com << ',' << a.area / eq.area << ',' << a.tension << ',' << bo << '\n';
        if (std::isnan(t_in) && a.y_com <= m.domain.height) t_in = a.t;
        if (std::isnan(t_out) && a.y_com < 0.0) t_out = a.t;
        if (a.y_com >= 0.0 && a.y_com <= m.domain.height) {
            bo_min = std::min(bo_min, bo);
            bo_max = std::max(bo_max, bo);
        }
    }
    write_file(out / "fig5" / "area.csv", s.str());
    return {{"porosity", m.porosity},
            {"gap", c.fig5.gap},
            {"grains", m.grains.size()},
            {"x0", x0},
            {"status", to_string(r.status)},
            {"tortuosity", finite_or_null(r.tortuosity)},
            {"enters_medium_at", finite_or_null(t_in)},
            {"leaves_medium_at", finite_or_null(t_out)},
            {"area_ratio_min", r.area_min / eq.area},
            {"area_ratio_max", r.area_max / eq.area},
            {"bond_min_in_medium", finite_or_null(bo_min)},
            {"bond_max_in_medium", finite_or_null(bo_max)}};
}

// Paired differences of T against the reference (default dt, every-step sampling) on the
// same media and the same droplet starts.
nlohmann::json sensitivity(const SweepConfig& c, const fs::path& out) {
    const auto& sc = c.sensitivity;
    struct Variant {
        std::string name;
        SimParams p;
    };
    std::vector<Variant> variants;
    const SimParams ref = c.params;
    for (double dt : sc.dt) {
        SimParams p = ref;
        p.dt = dt;
        std::ostringstream n;
        n << "dt=" << dt;
        variants.push_back({n.str(), p});
    }
    for (int iv : sc.path_sample_interval) {
        SimParams p = ref;
        p.path_sample_interval = iv;
        variants.push_back({"path_sample_interval=" + std::to_string(iv), p});
    }
    std::vector<std::vector<DropletResult>> ref_runs;
    std::vector<Medium> media;
    std::vector<std::vector<double>> starts;
    for (int j = 0; j < sc.media; ++j) {
        MediumSpec spec;
        spec.porosity = sc.porosity;
        spec.radius = c.radius;
        spec.seed = medium_seed(c.seed ^ 0x5e75ull, 0, j);
        media.push_back(generate_medium(spec));
        starts.push_back(droplet_starts(spec.seed, sc.droplets, 1.0));
        ref_runs.push_back(simulate_droplets(media.back(), ref, starts.back()));
    }
    std::ostringstream csv;
    csv.precision(17);
    csv << "variant,medium,droplet,t_reference,t_variant,difference\n";
    nlohmann::json rows = nlohmann::json::array();
    for (const Variant& v : variants) {
        double sum = 0, sum2 = 0, tv = 0;
        long n = 0, stuck = 0;
        for (std::size_t j = 0; j < media.size(); ++j) {
            const auto runs = simulate_droplets(media[j], v.p, starts[j]);
            for (std::size_t k = 0; k < runs.size(); ++k) {
                const DropletResult& a = ref_runs[j][k];
                const DropletResult& b = runs[k];
                stuck += b.status != Status::exited;
                if (a.status != Status::exited || b.status != Status::exited) continue;
                const double d = b.tortuosity - a.tortuosity;
                csv << v.name << ',' << j << ',' << k << ',' << a.tortuosity << ',' << b.tortuosity << ',' << d << '\n';
                sum += d;
                sum2 += d * d;
                tv += b.tortuosity;
                ++n;
            }
        }
        const double mean = n ? sum / n : NAN;
        const double se = n > 1 ? std::sqrt((sum2 - n * mean * mean) / (n - 1) / n) : NAN;
        rows.push_back(
            {{"variant", v.name},
             {"pairs", n},
             {"mean_t", finite_or_null(n ? tv / n : NAN)},
             {"mean_difference", finite_or_null(mean)},
             {"se_difference", finite_or_null(se)},
             {"not_exited_fraction", static_cast<double>(stuck) / (media.size() * sc.droplets)}});
    }
    write_file(out / "sensitivity" / "paired.csv", csv.str());
    return {{"porosity", sc.porosity}, {"media", sc.media}, {"droplets", sc.droplets},
            {"reference", {{"dt", ref.dt}, {"path_sample_interval", ref.path_sample_interval}}}, {"variants", rows}};
}

}  // namespace

Command add_sweep_command(CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand("sweep", "Porosity sweep of droplet tortuosity and the paper's figures");
    auto config = std::make_shared<std::string>();
    auto out_dir = std::make_shared<std::string>();
    cmd->add_option("--config", *config, "Sweep config JSON (droptort.sweep/1)")->required();
    cmd->add_option("--out", *out_dir, "Output folder (a sweep found there with the same config is resumed)")->required();
    return [config, out_dir, &global]() {
        // Every rank reads the config; rank 0 alone reads the checkpoint and writes.
        SweepConfig c;
        const fs::path out(*out_dir);
        const fs::path ckpt = out / "checkpoint.jsonl";
        std::vector<MediumOutcome> outcomes;
        mpi_agree([&] {
            c = sweep_config_from_json(read_json_file(*config, "--config"), *config);
            if (!mpi_root()) return;
            std::error_code ec;
            fs::create_directories(out, ec);
            if (ec) throw InputError("--out", "cannot create folder '" + out.string() + "': " + ec.message());
            const std::string cfg_text = sweep_config_to_json(c).dump(1) + "\n";
            if (fs::exists(ckpt)) {
                if (!fs::exists(out / "config.json") || read_text_file((out / "config.json").string(), "--out") != cfg_text)
                    throw InputError("--out", "'" + out.string() + "' holds a sweep with another config: use another --out");
                outcomes = read_sweep_checkpoint(c, ckpt);
                if (!global.quiet) std::fprintf(stderr, "sweep: resuming, %zu media done\n", outcomes.size());
            }
            write_file(out / "config.json", cfg_text);
        });

        const EquilibriumRing eq = equilibrium_ring(c.params);
        std::vector<double> s0;  // each variant's S0 (np, mass and springs change it)
        for (int v = 0; v < c.variant_count(); ++v) s0.push_back(v == 0 ? eq.area : equilibrium_area(c.params_of(v)));
        const int np = static_cast<int>(c.porosities.size()), nv = c.variant_count();
        auto task = [&](int v, int i, int j) { return (v * np + i) * c.media + j; };
        auto run_task = [&](int t) {
            const int v = t / (np * c.media), i = t / c.media % np;
            return run_medium(c, v, i, t % c.media, s0[static_cast<std::size_t>(v)]);
        };
        // MPI: a unit is kMediaPerUnit media's task numbers, its result their checkpoint lines.
        // Two, not one: every message costs both sides polling wake-ups, and a unit of one
        // medium of 8 droplets is about 10 ms.
        constexpr std::size_t kMediaPerUnit = 2;
        std::unique_ptr<WorkFarm> farm;
        if (mpi_distributed()) {
            farm = std::make_unique<WorkFarm>(
                [&](const std::string& unit) {
                    std::istringstream in(unit);
                    std::string lines;
                    for (int t; in >> t;) lines += outcome_to_json(run_task(t)).dump() + "\n";
                    return lines;
                },
                nullptr, 0, 1);
            if (!mpi_root()) {
                farm->serve();
                return 0;
            }
        }
        std::vector<char> done(static_cast<std::size_t>(nv * np * c.media), 0);
        for (const MediumOutcome& m : outcomes) done[static_cast<std::size_t>(task(m.variant, m.porosity_index, m.medium))] = 1;
        // Medium by medium, every porosity and variant of a medium together: an interrupted
        // study holds complete pairs for the media it finished.
        std::vector<int> todo;
        for (int j = 0; j < c.media; ++j)
            for (int i = 0; i < np; ++i)
                for (int v = 0; v < nv; ++v)
                    if (!done[static_cast<std::size_t>(task(v, i, j))]) todo.push_back(task(v, i, j));

        std::FILE* ck = std::fopen(ckpt.c_str(), "ab");
        if (!ck) throw std::runtime_error("cannot write '" + ckpt.string() + "'");
        std::mutex mu;
        const auto t0 = std::chrono::steady_clock::now();
        long sims = 0;
        double point_steps = 0;
        auto last = t0;
        const std::size_t before = outcomes.size();
        ProgressLine line = ProgressLine::for_stderr();
        // Ctrl-C: start no new medium, keep the finished ones (a second Ctrl-C quits at once).
        const std::atomic<bool>& g_interrupted = install_ctrl_c();
        auto record = [&](MediumOutcome m, const std::string& json_line) {
            std::lock_guard<std::mutex> lock(mu);
            std::fputs((json_line + "\n").c_str(), ck);
            std::fflush(ck);  // a killed sweep loses at most the medium being written
            sims += static_cast<long>(m.droplets.size());
            for (const DropletRow& d : m.droplets) point_steps += static_cast<double>(d.steps) * c.params_of(m.variant).np;
            outcomes.push_back(std::move(m));
            const auto now = std::chrono::steady_clock::now();
            if (!global.quiet && (now - last > std::chrono::milliseconds(500) || outcomes.size() == done.size())) {
                last = now;
                const double el = std::chrono::duration<double>(now - t0).count();
                const double per = el / static_cast<double>(outcomes.size() - before);
                char buf[200];
                std::snprintf(buf, sizeof buf, "sweep: %zu/%zu media, %.0f droplets/s, %.1f ns/point-step (all cores), ~%.0f s left",
                              outcomes.size(), done.size(), sims / el, el * 1e9 / point_steps,
                              per * static_cast<double>(done.size() - outcomes.size()));
                line.update(buf, el);
            }
        };
        if (farm) {
            std::vector<std::string> units;
            for (std::size_t k = 0; k < todo.size(); ++k)
                if (k % kMediaPerUnit == 0) units.push_back(std::to_string(todo[k]));
                else units.back() += " " + std::to_string(todo[k]);
            farm->run(
                units,
                [&](std::size_t, std::string result) {
                    std::istringstream in(result);
                    for (std::string json_line; std::getline(in, json_line);)
                        record(outcome_from_json(nlohmann::json::parse(json_line), "a rank's medium"), json_line);
                },
                [&] { return g_interrupted.load(); });
            report_traffic(farm->traffic(), global.quiet, "sweep");
            farm.reset();
        } else {
            tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t k) {
                if (g_interrupted) return;
                MediumOutcome m = run_task(todo[k]);
                const std::string json_line = outcome_to_json(m).dump();
                record(std::move(m), json_line);
            });
        }
        std::fclose(ck);
        if (!global.quiet) line.finish();
        signal(SIGINT, SIG_DFL);
        if (g_interrupted) {
            if (!global.quiet)
                std::fprintf(stderr, "sweep: interrupted, %zu/%zu media kept in %s; run the same command again to continue\n",
                             outcomes.size(), done.size(), ckpt.string().c_str());
            return 130;
        }
        const double sweep_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::sort(outcomes.begin(), outcomes.end(), [](const MediumOutcome& a, const MediumOutcome& b) {
            return std::tie(a.variant, a.porosity_index, a.medium) < std::tie(b.variant, b.porosity_index, b.medium);
        });
        std::vector<MediumOutcome> all;  // every variant's; the figures below are the reference's
        if (nv > 1) {
            all = outcomes;
            std::erase_if(outcomes, [](const MediumOutcome& m) { return m.variant != 0; });
        }

        // Fig. 4: per-porosity means and the two fits.
        const auto rows = summarise(c, outcomes);
        std::vector<double> phi, tt;
        nlohmann::json per = nlohmann::json::array();
        for (const PorosityRow& r : rows) {
            per.push_back(porosity_row_to_json(
                r, r.droplets ? static_cast<double>(r.stuck) / r.droplets : 0.0));
            if (std::isfinite(r.mean_t)) {
                phi.push_back(r.porosity);
                tt.push_back(r.mean_t);
            }
        }
        const PowerLawFit pw = fit_power_law(phi, tt);
        const LogLawFit lg = fit_log_law(phi, tt);
        write_file(out / "fig4" / "droplets.csv", droplets_csv(c, outcomes, eq.area));
        write_file(out / "fig4" / "media.csv", media_csv(c, outcomes));

        // Fig. 7: per-medium points averaged in bins of porosity and of tortuosity.
        std::vector<double> mphi, mt;
        for (const MediumOutcome& m : outcomes)
            if (std::isfinite(m.mean_t())) {
                mphi.push_back(m.porosity);
                mt.push_back(m.mean_t());
            }
        std::ostringstream f7;
        f7.precision(10);
        f7 << "binned_by,porosity,tortuosity,se_porosity,se_tortuosity,points\n";
        for (BinBy by : {BinBy::porosity, BinBy::tortuosity})
            for (const BinPoint& b : bin_average(mphi, mt, by, c.averaging_chunk))
                f7 << (by == BinBy::porosity ? "porosity" : "tortuosity") << ',' << b.phi << ',' << b.t << ','
                   << b.se_phi << ',' << b.se_t << ',' << b.n << '\n';
        write_file(out / "fig7" / "averages.csv", f7.str());

        // Bond number (Eq. 10): Bo = rho g L^2 / sigma, rho = droplet mass / S0, L = R0.
        const double g = std::hypot(c.params.gravity_x, c.params.gravity_y);
        const double rho = c.params.np * c.params.point_mass / eq.area;
        const double rho_g_l2 = rho * g * c.params.R0 * c.params.R0;
        nlohmann::json summary = {
            {"schema", "droptort.sweep-summary/1"},
            {"config", sweep_config_to_json(c)},
            {"per_porosity", per},
            {"fits",
             {{"power_law",
               {{"model", "T = a - c phi^b"},
                {"a", pw.a},
                {"b", pw.b},
                {"c", pw.c},
                {"se_a", finite_or_null(pw.se_a)},
                {"se_b", finite_or_null(pw.se_b)},
                {"se_c", finite_or_null(pw.se_c)},
                {"rss", pw.rss},
                {"aic", pw.aic},
                {"residuals", pw.residuals},
                {"converged", pw.converged},
                {"paper", {{"a", 1.58}, {"b", 3.87}, {"c", 0.58}}}}},
              {"log_law",
               {{"model", "T = 1 - p ln phi"},
                {"p", lg.p},
                {"se_p", finite_or_null(lg.se_p)},
                {"rss", lg.rss},
                {"aic", lg.aic},
                {"residuals", lg.residuals},
                {"hydrodynamic_p", 0.77}}}}},
            {"bond",
             {{"rho", rho},
              {"g", g},
              {"L", c.params.R0},
              {"sigma_equilibrium", eq.tension},
              {"equilibrium", rho_g_l2 / eq.tension},
              {"paper_equilibrium", 488}}},
            {"equilibrium_area_S0", eq.area},
            {"sweep_seconds_this_run", sweep_seconds},
        };
        if (c.fig3.droplets > 0) {
            MediumSpec spec;
            spec.porosity = c.fig3.porosity;
            spec.radius = c.radius;
            spec.seed = c.fig3.seed;
            const Medium m = generate_medium(spec);
            SimOptions o;
            o.record_path = true;
            const auto drops = simulate_droplets(m, c.params, droplet_starts(c.fig3.seed, c.fig3.droplets, 1.0), o);
            int exited = 0;
            for (const auto& d : drops) exited += d.status == Status::exited;
            char title[160];
            std::snprintf(title, sizeof title, "%d droplets, phi = %.3f: %d exited (grey paths)", c.fig3.droplets,
                          m.porosity, exited);
            fs::create_directories(out / "fig3");
            PendingFile png(out / "fig3" / "occupancy.png");
            render_occupancy_png(png.temp_path().string(), m, drops, start_height(m, c.params), title);
            png.commit();
            summary["fig3"] = {{"porosity", m.porosity}, {"droplets", c.fig3.droplets}, {"exited", exited}};
        }
        if (c.fig5.porosity > 0.0) {
            summary["fig5"] = fig5(c, out, eq, rho_g_l2);
            summary["bond"]["traversal_min"] = summary["fig5"]["bond_min_in_medium"];
            summary["bond"]["traversal_max"] = summary["fig5"]["bond_max_in_medium"];
            summary["bond"]["paper_traversal"] = {2.1, 1365};
        }
        if (c.sensitivity.media > 0) summary["sensitivity"] = sensitivity(c, out);
        if (nv > 1) {
            const VariantReport vr = summarise_variants(c, all);
            write_file(out / "variants" / "table.csv", vr.table_csv);
            write_file(out / "variants" / "media.csv", vr.media_csv);
            if (!vr.richardson_csv.empty()) write_file(out / "variants" / "richardson.csv", vr.richardson_csv);
            summary["variants"] = vr.summary;
        }
        write_file(out / "summary.json", summary.dump(1) + "\n");

        if (!global.quiet) {
            std::printf("%-8s %-9s %6s %8s %8s %10s %8s\n", "target", "porosity", "media", "droplets", "stuck", "mean T", "SE");
            for (const PorosityRow& r : rows)
                std::printf("%-8.3f %-9.4f %6d %8ld %7.1f%% %10.4f %8.4f\n", r.target, r.porosity, r.media, r.droplets,
                            r.droplets ? 100.0 * r.stuck / r.droplets : 0.0, r.mean_t, r.se_t);
            std::printf("power law T = a - c phi^b: a = %.3f +- %.3f, b = %.2f +- %.2f, c = %.3f +- %.3f (paper 1.58, 3.87, 0.58), AIC %.1f\n",
                        pw.a, pw.se_a, pw.b, pw.se_b, pw.c, pw.se_c, pw.aic);
            std::printf("log law T = 1 - p ln phi: p = %.3f +- %.3f, AIC %.1f\n", lg.p, lg.se_p, lg.aic);
            std::printf("Bond number at equilibrium %.1f (paper 488)\n", rho_g_l2 / eq.tension);
            if (nv > 1) {
                std::printf("paired variants (same media and starts), difference from the reference +- SE over media:\n");
                for (const auto& v : summary["variants"]["list"])
                    for (const auto& r : v["per_porosity"])
                        std::printf("  %-28s phi %.3f  T %.4f +- %.4f  diff %+.4f +- %.4f  stuck %.1f%%\n",
                                    v["name"].get<std::string>().c_str(), r["target_porosity"].get<double>(),
                                    r["mean_tortuosity"].is_null() ? NAN : r["mean_tortuosity"].get<double>(),
                                    r["se_tortuosity"].is_null() ? NAN : r["se_tortuosity"].get<double>(),
                                    r["difference"].is_null() ? NAN : r["difference"].get<double>(),
                                    r["se_difference"].is_null() ? NAN : r["se_difference"].get<double>(),
                                    r["stuck_fraction"].is_null() ? NAN : 100.0 * r["stuck_fraction"].get<double>());
                if (!summary["variants"]["richardson"].is_null())
                    for (const auto& r : summary["variants"]["richardson"])
                        std::printf("  Richardson phi %.3f: order %.2f +- %.2f, limit %.4f +- %.4f (first order: %.4f +- %.4f)\n",
                                    r["target_porosity"].get<double>(), r["order"].is_null() ? NAN : r["order"].get<double>(),
                                    r["se_order"].is_null() ? NAN : r["se_order"].get<double>(),
                                    r["limit"].is_null() ? NAN : r["limit"].get<double>(),
                                    r["se_limit"].is_null() ? NAN : r["se_limit"].get<double>(),
                                    r["limit_first_order"].is_null() ? NAN : r["limit_first_order"].get<double>(),
                                    r["se_limit_first_order"].is_null() ? NAN : r["se_limit_first_order"].get<double>());
            }
            std::printf("wrote %s/summary.json (sweep %.1f s)\n", out.string().c_str(), sweep_seconds);
        }
        return 0;
    };
}

}  // namespace droptort
