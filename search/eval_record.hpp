#pragma once
// One evaluation as the evaluator saw it: the trace row, and the checkpoint line a resumed
// search replays instead of simulating again.
#include <cstdint>
#include <span>

#include <nlohmann/json.hpp>

#include "objectives/evaluation.hpp"

namespace droptort {

struct EvalRecord {
    long index = 0;           // 1-based evaluation number of the search
    int stream = 0;           // 0: the main evaluator; k: multi-start run k
    long local = 0;           // 1-based evaluation number within its stream
    double wall = 0.0;        // seconds since the search started
    std::uint64_t hash = 0;   // of the candidate's coordinates: a replay must see the same ones
    double best = 0.0;        // best feasible value after this evaluation (NaN before any)
    bool replayed = false;    // served from a checkpoint
    Evaluation e;
};

std::uint64_t hash_candidate(std::span<const double> x);

nlohmann::json record_to_json(const EvalRecord& r);
EvalRecord record_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace droptort
