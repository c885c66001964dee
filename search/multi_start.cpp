#include "search/multi_start.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace droptort {

void run_multi_start(Evaluator& ev, int runs, const std::function<void(Evaluator& child, int k)>& body) {
    const long share = std::max(1L, ev.remaining() / runs);
    std::vector<Evaluator> children;
    children.reserve(static_cast<std::size_t>(runs));
    for (int k = 0; k < runs; ++k) children.push_back(ev.child(k + 1, share));
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(runs));
    if (ev.farm()) {
        // The simulations run on the farm (other MPI ranks): every run at once, each in a
        // thread of its own that mostly waits, so that all their batches are out together
        // (one run per rank) however few threads this process has.
        std::vector<std::thread> threads;
        for (int k = 0; k < runs; ++k)
            threads.emplace_back([&, k] {
                try {
                    body(children[static_cast<std::size_t>(k)], k);
                } catch (...) {
                    errors[static_cast<std::size_t>(k)] = std::current_exception();
                }
            });
        for (std::thread& t : threads) t.join();
    } else {
        tbb::parallel_for(0, runs, [&](int k) {
            try {
                // Isolated: while this run waits inside its own parallel batches, its thread
                // must not pick up another run, whose NLopt seeding (per thread) would change
                // this one's.
                tbb::this_task_arena::isolate([&] { body(children[static_cast<std::size_t>(k)], k); });
            } catch (...) {
                errors[static_cast<std::size_t>(k)] = std::current_exception();
            }
        });
    }
    for (Evaluator& c : children) ev.absorb(c);
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace droptort
