#pragma once
// Independent runs of one optimizer in parallel (NLopt multi-start, pagmo islands): run k
// gets its own child evaluator (stream k + 1) with an equal share of the remaining budget;
// children are absorbed in run order, so the trace does not depend on the thread count.
#include <functional>

#include "search/evaluator.hpp"

namespace droptort {

// Calls body(child, k) for k in [0, runs) on TBB threads. An exception of a run is rethrown
// (the first in run order) after every run has ended and been absorbed.
void run_multi_start(Evaluator& ev, int runs, const std::function<void(Evaluator& child, int k)>& body);

}  // namespace droptort
