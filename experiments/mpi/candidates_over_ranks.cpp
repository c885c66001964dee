#include "experiments/mpi/candidates_over_ranks.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "search/eval_record.hpp"

namespace droptort {

namespace {

template <class T>
void put(std::string& s, const T& v) {
    s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

class Reader {
  public:
    explicit Reader(const std::string& s) : s_(s) {}
    template <class T>
    T get() {
        T v;
        take(&v, sizeof v);
        return v;
    }
    void take(void* to, std::size_t n) {
        if (pos_ + n > s_.size()) throw std::runtime_error("MPI: a truncated search message");
        std::memcpy(to, s_.data() + pos_, n);
        pos_ += n;
    }
    std::size_t left() const { return s_.size() - pos_; }

  private:
    const std::string& s_;
    std::size_t pos_ = 0;
};

// Doubles as their bytes, so a layout or a path travels exactly.
void put_doubles(std::string& s, const double* v, std::size_t n) {
    put(s, static_cast<std::uint32_t>(n));
    s.append(reinterpret_cast<const char*>(v), n * sizeof(double));
}
std::vector<double> get_doubles(Reader& r) {
    std::vector<double> v(r.get<std::uint32_t>());
    r.take(v.data(), v.size() * sizeof(double));
    return v;
}

// A unit: the shortcuts (four flags, the race's start count and threshold, the path interval),
// whether the candidates are moves and of which layout, then the candidates.
std::string unit_bytes(const EvaluationShortcuts& s, const std::vector<double>* moves_of,
                       std::span<const std::vector<double>* const> xs) {
    std::string b;
    for (bool f : {s.stop_at_failure, s.stop_at_stuck, s.skip_below_band, s.skip_above_band})
        put(b, static_cast<std::uint8_t>(f));
    put(b, static_cast<std::int32_t>(s.race_starts));
    put(b, s.race_below);
    put(b, static_cast<std::int32_t>(s.path_every));
    put(b, static_cast<std::uint8_t>(moves_of != nullptr));
    if (moves_of) put_doubles(b, moves_of->data(), moves_of->size());
    put(b, static_cast<std::uint32_t>(xs.size()));
    for (const std::vector<double>* x : xs) put_doubles(b, x->data(), x->size());
    return b;
}

// A result: the Evaluation's fields, the steps resumed, then the paths (a count, then each
// path's points as t, x, y).
void put_result(std::string& s, const FarmEvaluation& f) {
    const Evaluation& e = f.e;
    for (double v : {e.value, e.fitness, e.tortuosity, e.porosity, e.violation, e.stuck_fraction}) put(s, v);
    put(s, static_cast<std::int64_t>(e.steps));
    put(s, static_cast<std::int32_t>(e.failed));
    put(s, static_cast<std::uint8_t>(e.feasible));
    put(s, static_cast<std::uint32_t>(e.status.size()));
    s += e.status;
    put(s, static_cast<std::uint32_t>(e.touched_grains.size()));
    for (int g : e.touched_grains) put(s, static_cast<std::int32_t>(g));
    put(s, static_cast<std::uint32_t>(e.shortcut.size()));
    s += e.shortcut;
    put(s, static_cast<std::int64_t>(f.resumed_steps));
    put(s, static_cast<std::uint32_t>(f.paths.size()));
    static_assert(sizeof(PathPoint) == 3 * sizeof(double));
    for (const std::vector<PathPoint>& p : f.paths)
        put_doubles(s, reinterpret_cast<const double*>(p.data()), 3 * p.size());
}

FarmEvaluation get_result(Reader& r) {
    FarmEvaluation f;
    Evaluation& e = f.e;
    for (double* v : {&e.value, &e.fitness, &e.tortuosity, &e.porosity, &e.violation, &e.stuck_fraction})
        *v = r.get<double>();
    e.steps = static_cast<long>(r.get<std::int64_t>());
    e.failed = r.get<std::int32_t>();
    e.feasible = r.get<std::uint8_t>() != 0;
    e.status.resize(r.get<std::uint32_t>());
    r.take(e.status.data(), e.status.size());
    e.touched_grains.resize(r.get<std::uint32_t>());
    for (int& g : e.touched_grains) g = r.get<std::int32_t>();
    e.shortcut.resize(r.get<std::uint32_t>());
    r.take(e.shortcut.data(), e.shortcut.size());
    f.resumed_steps = static_cast<long>(r.get<std::int64_t>());
    f.paths.resize(r.get<std::uint32_t>());
    for (std::vector<PathPoint>& p : f.paths) {
        const std::vector<double> v = get_doubles(r);
        if (v.size() % 3 != 0) throw std::runtime_error("MPI: a path of a search message is cut");
        p.resize(v.size() / 3);
        std::memcpy(p.data(), v.data(), v.size() * sizeof(double));
    }
    return f;
}

// Recordings a rank keeps: the layouts moved of a search (and of a multi-start run's searches
// at once) and the candidates since. A few megabytes each for the default objective's 32
// starts; 16 cover a path-guided batch's candidates on one rank and the layouts moved.
constexpr std::size_t kKeptRecordings = 16;

}  // namespace

std::shared_ptr<const MediumRecording> RankRecordings::find(const std::vector<double>& x) {
    for (std::size_t i = 0; i < list_.size(); ++i) {
        if (!same_candidate(list_[i].x, x)) continue;
        std::rotate(list_.begin(), list_.begin() + static_cast<std::ptrdiff_t>(i),
                    list_.begin() + static_cast<std::ptrdiff_t>(i) + 1);
        return list_.front().r;
    }
    return nullptr;
}

std::shared_ptr<const MediumRecording> RankRecordings::of(const Objective& objective, const std::vector<double>& x,
                                                          const EvaluationShortcuts& shortcuts) {
    {
        std::lock_guard<std::mutex> lk(mu_);
        if (auto r = find(x)) return last_ = r;
    }
    std::lock_guard<std::mutex> making(make_mu_);
    BatchRecordings rec;
    {
        std::lock_guard<std::mutex> lk(mu_);  // another thread may have made it meanwhile
        if (auto r = find(x)) return last_ = r;
        // x is usually a move of the layout moved before, which this rank has recorded: its
        // droplets resume from there (exact from any recording; one that does not match starts
        // afresh).
        rec.parent = last_;
    }
    // With the candidates' path interval, which the recording's key holds: a recording made
    // without paths would not match the candidates, whose paths are recorded.
    rec.record = true;
    std::vector<std::vector<std::vector<PathPoint>>> paths;
    const std::vector<double>* one[] = {&x};
    objective.evaluate_batch(one, shortcuts, shortcuts.path_every > 0 ? &paths : nullptr, &rec);
    std::shared_ptr<const MediumRecording> r = rec.recorded.empty() ? nullptr : rec.recorded.front();
    if (r) keep(x, r);
    std::lock_guard<std::mutex> lk(mu_);
    return last_ = r;
}

void RankRecordings::keep(const std::vector<double>& x, std::shared_ptr<const MediumRecording> r) {
    std::lock_guard<std::mutex> lk(mu_);
    if (find(x)) return;
    list_.insert(list_.begin(), Kept{x, std::move(r)});
    if (list_.size() > kept_) list_.pop_back();
}

CandidatesOverRanks::CandidatesOverRanks(const Objective& objective)
    : objective_(objective),
      recordings_(kKeptRecordings),
      // No queued units: a batch waits for its last candidate, and one queued behind a
      // running candidate on another rank would make rank 0 wait idle at the batch's end
      // (measured: the search workload of scripts/mpi_overhead.sh lost 3%).
      farm_([this](const std::string& unit) { return evaluate_unit(unit); }, nullptr, 0, 0) {}

std::string CandidatesOverRanks::evaluate_unit(const std::string& unit) {
    Reader r(unit);
    EvaluationShortcuts s;
    s.stop_at_failure = r.get<std::uint8_t>() != 0;
    s.stop_at_stuck = r.get<std::uint8_t>() != 0;
    s.skip_below_band = r.get<std::uint8_t>() != 0;
    s.skip_above_band = r.get<std::uint8_t>() != 0;
    s.race_starts = r.get<std::int32_t>();
    s.race_below = r.get<double>();
    s.path_every = r.get<std::int32_t>();
    const bool move = r.get<std::uint8_t>() != 0;
    const std::vector<double> parent = move ? get_doubles(r) : std::vector<double>{};
    std::vector<std::vector<double>> xs(r.get<std::uint32_t>());
    for (std::vector<double>& x : xs) x = get_doubles(r);
    if (r.left() != 0) throw std::runtime_error("MPI: a search message with bytes past its candidates");
    BatchRecordings rec;
    if (move) {
        rec.parent = recordings_.of(objective_, parent, s);
        rec.record = true;
    }
    std::vector<const std::vector<double>*> ptrs;
    for (const std::vector<double>& x : xs) ptrs.push_back(&x);
    std::vector<std::vector<std::vector<PathPoint>>> paths;
    std::vector<Evaluation> es =
        objective_.evaluate_batch(ptrs, s, s.path_every > 0 ? &paths : nullptr, move ? &rec : nullptr);
    std::string out;
    for (std::size_t i = 0; i < xs.size(); ++i) {
        FarmEvaluation f;
        f.e = std::move(es.at(i));
        if (i < paths.size()) f.paths = std::move(paths[i]);
        if (i < rec.resumed_steps.size()) f.resumed_steps = rec.resumed_steps[i];
        if (i < rec.recorded.size() && rec.recorded[i]) recordings_.keep(xs[i], rec.recorded[i]);
        put_result(out, f);
    }
    return out;
}

std::vector<FarmEvaluation> CandidatesOverRanks::evaluate(std::span<const std::vector<double>* const> candidates,
                                                          const EvaluationShortcuts& shortcuts,
                                                          const std::vector<double>* moves_of) {
    // One unit per slot, of consecutive candidates: the fewest messages, and the batch waits for
    // its last unit anyway. Measured on the path-guided workload of scripts/mpi_overhead.sh
    // (2 ranks, batches of 8): two or four units per slot, handed out as slots free, took the
    // same wall time and 1 to 3% more CPU.
    const std::size_t n = candidates.size();
    const std::size_t units_n = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, farm_.slots())));
    std::vector<std::string> units;
    std::vector<std::size_t> first;
    for (std::size_t u = 0; u < units_n; ++u) {
        const std::size_t a = n * u / units_n, b = n * (u + 1) / units_n;
        first.push_back(a);
        units.push_back(unit_bytes(shortcuts, moves_of, candidates.subspan(a, b - a)));
    }
    first.push_back(n);
    std::vector<FarmEvaluation> out(n);
    farm_.run(units, [&](std::size_t u, std::string result) {
        Reader r(result);
        for (std::size_t i = first[u]; i < first[u + 1]; ++i) {
            out[i] = get_result(r);
            resumed_steps_ += out[i].resumed_steps;
        }
        if (r.left() != 0) throw std::runtime_error("MPI: a search result with bytes past its evaluations");
    });
    return out;
}

}  // namespace droptort
