// The evaluation record's fields, once (Box2D's one-list lesson): every layout of a record
// follows from this list, so none is written by hand: the checkpoint's JSON lines, a
// multi-start child's binary spill, trace.csv's columns, the Python module's trace arrays and
// the generated file-format reference.
//
// DROPTORT_RECORD_FIELD(name, json key, type, member of EvalRecord, CSV format, doc)
//   name     trace.csv's column and the Python trace's key
//   key      the checkpoint line's key ("" : not in the checkpoint)
//   type     the member's C++ type
//   CSV      csv_none (not a column), csv_int, csv_g17 (reads back exactly), csv_fixed3,
//            csv_g6, csv_bool, csv_text
// Include with DROPTORT_RECORD_FIELD defined; it is undefined afterwards. Order is the
// columns' order.
DROPTORT_RECORD_FIELD(evaluation, "i", long, index, csv_int, "1-based evaluation number of the search")
DROPTORT_RECORD_FIELD(stream, "s", int, stream, csv_int, "0: the main search; k: multi-start run or island k")
DROPTORT_RECORD_FIELD(local, "l", long, local, csv_none, "1-based evaluation number within its stream")
DROPTORT_RECORD_FIELD(wall_seconds, "w", double, wall, csv_fixed3, "seconds since the search started")
DROPTORT_RECORD_FIELD(cpu_seconds, "c", double, cpu, csv_none, "the process's CPU seconds (all threads) since the search started: a resumed CPU-time budget goes on from it")
DROPTORT_RECORD_FIELD(value, "v", double, e.value, csv_g17, "the objective's value of the candidate")
DROPTORT_RECORD_FIELD(best_so_far, "best", double, best, csv_g17, "best feasible value after this evaluation (nan before any)")
DROPTORT_RECORD_FIELD(fitness, "f", double, e.fitness, csv_g17, "what the optimizer maximises: the value, or a rejected or penalised one")
DROPTORT_RECORD_FIELD(feasible, "ok", bool, e.feasible, csv_bool, "1: the candidate may become the best")
DROPTORT_RECORD_FIELD(status, "st", std::string, e.status, csv_text, "ok, stuck, porosity, gap, failed or raced")
DROPTORT_RECORD_FIELD(porosity, "phi", double, e.porosity, csv_g17, "the candidate's measured porosity")
DROPTORT_RECORD_FIELD(tortuosity, "T", double, e.tortuosity, csv_g17, "mean T of the starts that exited")
DROPTORT_RECORD_FIELD(stuck_fraction, "sf", double, e.stuck_fraction, csv_g6, "fraction of the objective's starts that ended stuck")
DROPTORT_RECORD_FIELD(steps, "n", long, e.steps, csv_int, "time steps simulated, all starts")
DROPTORT_RECORD_FIELD(violation, "vio", double, e.violation, csv_none, "the porosity constraint's violation (0: within the band)")
DROPTORT_RECORD_FIELD(failed, "fl", int, e.failed, csv_none, "starts whose simulation failed (NaN, blow-up)")
DROPTORT_RECORD_FIELD(hash, "h", std::uint64_t, hash, csv_none, "FNV-1a hash of the candidate's coordinates: a resume checks it")
DROPTORT_RECORD_FIELD(touched_grains, "tg", std::vector<int>, e.touched_grains, csv_none, "grains the starts touched, ascending")
DROPTORT_RECORD_FIELD(replayed, "", bool, replayed, csv_none, "served from a checkpoint instead of simulated")
DROPTORT_RECORD_FIELD(shortcut, "sc", std::string, e.shortcut, csv_text, "work the optimizer's decisions did not need (infeasible candidates of fitness 0 only): empty, none; stopped, its droplets stopped once a failed start, or more stuck ones than max_stuck_fraction allows, decided it, so value, tortuosity, stuck_fraction, failed and touched_grains count only the starts that ended by that step and steps adds that step for each other start; skipped, not simulated, its porosity out of the band decided it, so status is porosity and value, tortuosity, stuck_fraction and steps are 0; raced, decided on a first round of its starts that the optimizer's racing asked for, so status is raced and value, tortuosity, stuck_fraction and steps are that round's (docs/formats.md#search-trace)")
#undef DROPTORT_RECORD_FIELD
