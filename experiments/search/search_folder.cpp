#include "experiments/search/search_folder.hpp"

#include <algorithm>
#include <cstring>

#include "core/input_error.hpp"
#include "core/json_file.hpp"
#include "core/json_io.hpp"
#include "core/json_object.hpp"
#include "core/simulation.hpp"
#include "experiments/output/archive_output.hpp"
#include "experiments/output/file_io.hpp"
#include "experiments/output/render.hpp"
#include "search/registry.hpp"
#include "search/search_checkpoint.hpp"

namespace droptort {

namespace fs = std::filesystem;

namespace {

std::string json_text(const nlohmann::json& v) { return v.is_number() ? number_text(v.get<double>()) : v.dump(); }

// The first path where two JSON values differ ("" when equal).
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path) {
    if (a.is_object() && b.is_object()) {
        for (auto it = a.begin(); it != a.end(); ++it) {
            const std::string p = path.empty() ? it.key() : path + "." + it.key();
            if (!b.contains(it.key())) return p;
            if (std::string d = first_difference(it.value(), b[it.key()], p); !d.empty()) return d;
        }
        for (auto it = b.begin(); it != b.end(); ++it)
            if (!a.contains(it.key())) return path.empty() ? it.key() : path + "." + it.key();
        return "";
    }
    if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>() ? "" : path;
    return a == b ? "" : path;
}

nlohmann::json at_path(const nlohmann::json& j, const std::string& path) {
    const nlohmann::json* v = &j;
    std::size_t from = 0;
    while (from <= path.size()) {
        const std::size_t dot = std::min(path.find('.', from), path.size());
        const std::string key = path.substr(from, dot - from);
        if (!v->is_object() || !v->contains(key)) return nullptr;
        v = &(*v)[key];
        from = dot + 1;
    }
    return *v;
}

// The same grains in the same domain (provenance and stored porosity aside).
bool same_layout(const Medium& a, const Medium& b) {
    auto same = [](const Grain& g, const Grain& h) { return g.x == h.x && g.y == h.y && g.r == h.r; };
    return a.domain.width == b.domain.width && a.domain.height == b.domain.height &&
           a.domain.periodic_x == b.domain.periodic_x && a.overlapping == b.overlapping &&
           std::equal(a.grains.begin(), a.grains.end(), b.grains.begin(), b.grains.end(), same);
}

// Everything of a config but its medium and budget, with a registered optimizer's settings
// resolved (a plug-in's are as it gives them).
nlohmann::json comparable(SearchConfig c) {
    if (is_registered_optimizer(c.optimizer)) resolve_optimizer_settings(c);
    nlohmann::json j = search_config_to_json(c);
    j.erase("medium");
    j["budget"].erase("evaluations");
    j["budget"].erase("seconds");
    j["budget"].erase("cpu_seconds");
    return j;
}

// best.png: the best layout with the paths of its held-out starts (a subset of the largest
// epsilon's and of the inlet level's, thin), the middle start thick: where droplets go, not only
// the one the paper's objective follows. accepted.png: the paper's Fig. 6.
void write_pictures(const fs::path& out, const SearchSession& s, const SearchOutcome& o) {
    const SearchConfig& c = s.config();
    const Medium& best = o.best_medium;
    SimOptions so;
    so.record_path = true;
    const double mid = 0.5 * s.start().domain.width;
    const auto held_starts = held_out_starts(best, c.robustness, c.seed);
    const RobustnessLevel* headline = nullptr;  // the largest epsilon (1e-3 by default)
    const RobustnessLevel* inlet = nullptr;
    std::vector<double> eps_xs, inlet_xs;
    auto every_nth = [](const std::vector<double>& xs, std::size_t at_most) {
        std::vector<double> v;
        const std::size_t n = std::min(at_most, xs.size());
        for (std::size_t i = 0; i < n; ++i) v.push_back(xs[i * xs.size() / n]);
        return v;
    };
    for (std::size_t l = 0; l < o.held_out.size(); ++l) {
        if (o.held_out[l].inlet) {
            inlet = &o.held_out[l];
            inlet_xs = every_nth(held_starts[l], 25);
        } else if (!headline || o.held_out[l].epsilon > headline->epsilon) {
            headline = &o.held_out[l];
            eps_xs = every_nth(held_starts[l], 20);
        }
    }
    std::vector<double> xs{mid};
    xs.insert(xs.end(), eps_xs.begin(), eps_xs.end());
    xs.insert(xs.end(), inlet_xs.begin(), inlet_xs.end());
    const std::vector<DropletResult> drops = simulate_droplets(best, c.params, xs, so);
    const Evaluation e = o.best ? o.best->e : o.start.value_or(Evaluation{});
    char title[240], held[200] = "", legend[260];
    std::snprintf(title, sizeof title, "%s, %s objective: value %.4f, T(middle) %.4f%s", s.optimizer().name().c_str(),
                  s.objective().name().c_str(), e.value, o.middle.tortuosity,
                  o.middle.status == Status::exited ? "" : (std::string(" ") + to_string(o.middle.status)).c_str());
    if (headline)
        std::snprintf(held, sizeof held, "held-out mean T %.4f at eps %.0e (stuck %.0f%%)", headline->mean,
                      headline->epsilon, 100.0 * headline->stuck_fraction);
    if (inlet)
        std::snprintf(held + std::strlen(held), sizeof held - std::strlen(held), "%s%.4f across the inlet (stuck %.0f%%)",
                      headline ? ", " : "held-out mean T ", inlet->mean, 100.0 * inlet->stuck_fraction);
    std::snprintf(legend, sizeof legend,
                  "thick: the middle start; thin: %zu held-out starts at eps %.0e, %zu across the inlet\n"
                  "blue: exited, red: stuck; green dots: the starts; black ring: the droplet at the end",
                  eps_xs.size(), headline ? headline->epsilon : 0.0, inlet_xs.size());
    RenderOptions ro;
    ro.title = title;
    ro.subtitle = std::string(held) + "\n" + legend;
    ro.thick = 0;
    PendingFile png(out / "best.png");
    render_png(png.temp_path().string(), best, drops, start_height(best, c.params), ro);

    RenderOptions fig6;
    const auto& imps = o.improvements;
    const std::size_t from = imps.size() > 40 ? imps.size() - 40 : 0;
    const double mids[] = {mid};
    for (std::size_t i = from; i + 1 < imps.size(); ++i) {
        const Medium m = with_layout(s.start(), s.search_objective().full_layout(imps[i].layout));
        fig6.thin_paths.push_back(simulate_droplets(m, c.params, mids, so).front().path);
    }
    fig6.title = title;
    fig6.subtitle = std::string(held) +
                    "\nthick: the middle start; thin: the middle start in the layouts accepted before (the paper's Fig. 6)";
    PendingFile accepted(out / "accepted.png");
    render_png(accepted.temp_path().string(), best, {o.middle}, start_height(best, c.params), fig6);
    png.commit();
    accepted.commit();
}

}  // namespace

SearchConfig saved_search_config(const fs::path& out) {
    const fs::path saved = out / "config.json";
    if (!fs::exists(saved)) throw InputError("--resume", "no search to resume in '" + out.string() + "' (no config.json)");
    return search_config_from_json(read_json_file(saved.string(), "--resume"), saved.string(), true);
}

void check_same_medium(const Medium& saved, const Medium& given, const std::string& what, const std::string& hint) {
    if (!same_layout(saved, given)) throw InputError(what, "gives another medium than the saved search's" + hint);
}

void check_same_search(const SearchConfig& saved, const SearchConfig& given, const std::string& what,
                       const std::string& hint) {
    const nlohmann::json a = comparable(saved), b = comparable(given);
    if (const std::string d = first_difference(a, b, ""); !d.empty())
        throw InputError(what, "differs from the saved search at " + d + " (saved " + json_text(at_path(a, d)) +
                                   ", given " + json_text(at_path(b, d)) + ")" + hint);
}

SearchFolder::SearchFolder(fs::path out, bool resume) : out_(std::move(out)), resume_(resume) {
    std::error_code ec;
    fs::create_directories(out_, ec);
    if (ec) throw InputError("--out", "cannot create folder '" + out_.string() + "': " + ec.message());
    const fs::path ckpt = out_ / "checkpoint.jsonl";
    if (!resume_ && fs::exists(ckpt))
        throw InputError("--out", "'" + out_.string() + "' already holds a search: use --resume or another --out");
    if (resume_ && !fs::exists(out_ / "config.json"))
        throw InputError("--resume", "no search to resume in '" + out_.string() + "' (no config.json)");
}

SearchFolder::~SearchFolder() { close_streams(); }

void SearchFolder::close_streams() {
    if (checkpoint_) std::fclose(checkpoint_);
    if (trace_) std::fclose(trace_);
    checkpoint_ = trace_ = nullptr;
}

std::vector<EvalRecord> SearchFolder::open(const SearchSession& session) {
    const fs::path ckpt = out_ / "checkpoint.jsonl";
    std::vector<EvalRecord> records;
    if (resume_) records = read_search_checkpoint(ckpt);
    PendingFile cfg(out_ / "config.json");
    nlohmann::json cj = search_config_to_json(session.config());
    cj["medium"] = medium_to_json(session.start());  // self-contained
    cfg.write(cj.dump(1) + "\n");
    cfg.commit();

    const bool need_header = !resume_ || !fs::exists(ckpt) || fs::file_size(ckpt) == 0;
    checkpoint_ = std::fopen(ckpt.c_str(), resume_ ? "ab" : "wb");
    if (!checkpoint_) throw std::runtime_error("cannot write '" + ckpt.string() + "'");
    if (need_header) std::fprintf(checkpoint_, "{\"schema\":\"%s\"}\n", kSearchCheckpointSchema);
    const fs::path partial = out_ / "trace.csv.partial";
    trace_ = std::fopen(partial.c_str(), "wb");
    if (!trace_) throw std::runtime_error("cannot write '" + partial.string() + "'");
    std::fputs(trace_csv_header().c_str(), trace_);
    return records;
}

SearchHooks SearchFolder::hooks(SearchHooks also) {
    SearchHooks h;
    h.trace = [this, next = std::move(also.trace)](const EvalRecord& r) {
        std::fputs(trace_csv_row(r).c_str(), trace_);
        if (next) next(r);
    };
    h.checkpoint = [this, next = std::move(also.checkpoint)](const EvalRecord& r) {
        const std::string line = record_to_json(r).dump() + "\n";
        {
            std::lock_guard<std::mutex> lock(checkpoint_mutex_);
            std::fputs(line.c_str(), checkpoint_);
            std::fflush(checkpoint_);  // a killed run loses at most the line being written
        }
        if (next) next(r);
    };
    return h;
}

void SearchFolder::finish(const SearchSession& session, const SearchOutcome& o) {
    close_streams();
    PendingFile best(out_ / "best.json");
    best.write(session.best_json(o).dump(1) + "\n");
    write_pictures(out_, session, o);
    if (!o.archive.is_null())
        write_archive(out_, o.archive, session.start(), session.config().params,
                      [&](const std::vector<double>& x) { return session.search_objective().full_layout(x); });
    best.commit();
    fs::rename(out_ / "trace.csv.partial", out_ / "trace.csv");
}

void SearchFolder::abandon() {
    close_streams();
    std::error_code ec;
    fs::rename(out_ / "trace.csv.partial", out_ / "trace.csv", ec);
}

std::string held_out_lines(const std::vector<RobustnessLevel>& levels) {
    std::string s;
    char buf[256], name[32];
    for (const RobustnessLevel& r : levels) {
        if (r.inlet) std::snprintf(name, sizeof name, "inlet");
        else std::snprintf(name, sizeof name, "eps %-7.0e", r.epsilon);
        std::snprintf(buf, sizeof buf,
                      "  %-11s mean %.4f (stuck as 0), exited %.4f, median %.4f, min %.4f, stuck %.1f%%, failed %d\n",
                      name, r.mean, r.mean_exited, r.median, r.min, 100.0 * r.stuck_fraction, r.failed);
        s += buf;
    }
    return s;
}

}  // namespace droptort
