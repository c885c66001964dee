#include "search/pagmo_problem.hpp"

#include <cmath>
#include <limits>

namespace droptort {

double PagmoProblem::minimised(const Evaluation& e) {
    // Objectives return finite fitness; a non-finite one must not poison pagmo's sorting.
    return std::isfinite(e.fitness) ? -e.fitness : std::numeric_limits<double>::max();
}

pagmo::vector_double PagmoProblem::fitness(const pagmo::vector_double& x) const {
    const auto e = ev_->evaluate(x);
    if (!e) throw PagmoBudgetReached();
    return {minimised(*e)};
}

pagmo::vector_double PagmoProblem::batch_fitness(const pagmo::vector_double& xs) const {
    const std::size_t n = ev_->space().size();
    std::vector<std::vector<double>> batch;
    for (std::size_t i = 0; i + n <= xs.size(); i += n)
        batch.emplace_back(xs.begin() + static_cast<std::ptrdiff_t>(i), xs.begin() + static_cast<std::ptrdiff_t>(i + n));
    const auto results = ev_->evaluate(batch);
    pagmo::vector_double f;
    f.reserve(results.size());
    for (const auto& r : results) {
        if (!r) throw PagmoBudgetReached();  // the part within the budget is already counted
        f.push_back(minimised(*r));
    }
    return f;
}

std::pair<pagmo::vector_double, pagmo::vector_double> PagmoProblem::get_bounds() const {
    return {ev_->space().lower, ev_->space().upper};
}

}  // namespace droptort
