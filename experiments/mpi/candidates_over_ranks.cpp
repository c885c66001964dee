#include "experiments/mpi/candidates_over_ranks.hpp"

#include <cstring>
#include <stdexcept>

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
        if (pos_ + n > s_.size()) throw std::runtime_error("MPI: a truncated evaluation message");
        std::memcpy(to, s_.data() + pos_, n);
        pos_ += n;
    }

  private:
    const std::string& s_;
    std::size_t pos_ = 0;
};

}  // namespace

std::string evaluation_bytes(const Evaluation& e) {
    std::string s;
    for (double v : {e.value, e.fitness, e.tortuosity, e.porosity, e.violation, e.stuck_fraction})
        put(s, v);
    put(s, static_cast<std::int64_t>(e.steps));
    put(s, static_cast<std::int32_t>(e.failed));
    put(s, static_cast<std::uint8_t>(e.feasible));
    put(s, static_cast<std::uint32_t>(e.status.size()));
    s += e.status;
    put(s, static_cast<std::uint32_t>(e.touched_grains.size()));
    for (int g : e.touched_grains) put(s, static_cast<std::int32_t>(g));
    put(s, static_cast<std::uint32_t>(e.shortcut.size()));
    s += e.shortcut;
    return s;
}

Evaluation evaluation_from_bytes(const std::string& b) {
    Reader r(b);
    Evaluation e;
    for (double* v :
         {&e.value, &e.fitness, &e.tortuosity, &e.porosity, &e.violation, &e.stuck_fraction})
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
    return e;
}

std::string layout_bytes(const std::vector<double>& x) {
    return std::string(reinterpret_cast<const char*>(x.data()), x.size() * sizeof(double));
}

std::vector<double> layout_from_bytes(const std::string& b) {
    std::vector<double> x(b.size() / sizeof(double));
    std::memcpy(x.data(), b.data(), x.size() * sizeof(double));
    return x;
}

namespace {

// The shortcuts a unit carries before its layout (paths are not recorded on a farm): four
// flags, then the race's start count and threshold as their bytes.
constexpr std::size_t kShortcutBytes = 4 + sizeof(int) + sizeof(double);
std::string shortcut_bytes(const EvaluationShortcuts& s) {
    std::string b = {static_cast<char>(s.stop_at_failure), static_cast<char>(s.stop_at_stuck),
                     static_cast<char>(s.skip_below_band), static_cast<char>(s.skip_above_band)};
    b.append(reinterpret_cast<const char*>(&s.race_starts), sizeof(int));
    b.append(reinterpret_cast<const char*>(&s.race_below), sizeof(double));
    return b;
}

Evaluation evaluate_unit(const Objective& objective, const std::string& unit) {
    if (unit.size() < kShortcutBytes) throw std::runtime_error("MPI: a truncated candidate message");
    EvaluationShortcuts s;
    s.stop_at_failure = unit[0] != 0;
    s.stop_at_stuck = unit[1] != 0;
    s.skip_below_band = unit[2] != 0;
    s.skip_above_band = unit[3] != 0;
    std::memcpy(&s.race_starts, unit.data() + 4, sizeof(int));
    std::memcpy(&s.race_below, unit.data() + 4 + sizeof(int), sizeof(double));
    const std::vector<double> x = layout_from_bytes(unit.substr(kShortcutBytes));
    const std::vector<double>* one[] = {&x};
    return objective.evaluate_batch(one, s, nullptr).front();
}

}  // namespace

CandidatesOverRanks::CandidatesOverRanks(const Objective& objective)
    : objective_(objective),
      // No queued units: a batch waits for its last candidate, and one queued behind a
      // running candidate on another rank would make rank 0 wait idle at the batch's end
      // (measured: the search workload of scripts/mpi_overhead.sh lost 3%).
      farm_([this](const std::string& unit) { return evaluation_bytes(evaluate_unit(objective_, unit)); }, nullptr, 0,
            0) {}

std::vector<Evaluation> CandidatesOverRanks::evaluate(
    std::span<const std::vector<double>* const> candidates) {
    return evaluate(candidates, EvaluationShortcuts{});
}

std::vector<Evaluation> CandidatesOverRanks::evaluate(
    std::span<const std::vector<double>* const> candidates, const EvaluationShortcuts& shortcuts) {
    std::vector<std::string> units;
    units.reserve(candidates.size());
    for (const std::vector<double>* x : candidates) units.push_back(shortcut_bytes(shortcuts) + layout_bytes(*x));
    std::vector<Evaluation> out(candidates.size());
    farm_.run(units,
              [&](std::size_t i, std::string result) { out[i] = evaluation_from_bytes(result); });
    return out;
}

}  // namespace droptort
