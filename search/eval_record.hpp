#pragma once
/// \file
/// One evaluation as the evaluator saw it: the trace row, and the checkpoint line a resumed
/// search replays instead of simulating again. Its fields are listed once, in
/// search/eval_record_fields.inl, and every layout below follows from that list.
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "objectives/evaluation.hpp"

namespace droptort {

/// One evaluation with its place in the search: a trace row and a checkpoint line.
struct EvalRecord {
    long index = 0;           ///< 1-based evaluation number of the search
    int stream = 0;           ///< 0: the main evaluator; k: multi-start run k
    long local = 0;           ///< 1-based evaluation number within its stream
    double wall = 0.0;        ///< seconds since the search started
    double cpu = 0.0;         ///< the process's CPU seconds since then
    std::uint64_t hash = 0;   ///< of the candidate's coordinates: a replay must see the same ones
    double best = 0.0;        ///< best feasible value after this evaluation (NaN before any)
    bool replayed = false;    ///< served from a checkpoint
    Evaluation e;
};

std::uint64_t hash_candidate(std::span<const double> x);
/// The same coordinates, bit for bit (so -0.0 is not 0.0 and a NaN matches only itself): the
/// identity hash_candidate hashes.
bool same_candidate(std::span<const double> a, std::span<const double> b);

/// The checkpoint line (doubles that are not finite as null) and its strict inverse.
nlohmann::json record_to_json(const EvalRecord& r);
EvalRecord record_from_json(const nlohmann::json& j, const std::string& where);

/// The binary layout of a multi-start child's spill file: every field, in list order.
void write_record(std::FILE* f, const EvalRecord& r);  ///< throws std::runtime_error on a write error
bool read_record(std::FILE* f, EvalRecord& r);         ///< false at the end; throws on a torn record

/// trace.csv: the header line and one row (each with its newline).
std::string trace_csv_header();
std::string trace_csv_row(const EvalRecord& r);

/// The list itself, for the Python module's trace arrays and the generated reference.
struct RecordField {
    std::string name;  ///< trace.csv's column (also where the field is not a column)
    std::string key;   ///< the checkpoint's key ("" : none)
    std::string type;  ///< "integer", "number", "boolean", "text", "integer list"
    bool csv;          ///< a trace.csv column
    std::string doc;
};
const std::vector<RecordField>& record_fields();
// The list as the reference gives it: [{name, json, type, csv, doc}].
nlohmann::json record_fields_to_json();

}  // namespace droptort
