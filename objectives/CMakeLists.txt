# What a search maximizes (docs/model.md#objectives-and-search): the Objective interface, the single / robust droplet
# tortuosity objectives and the held-out robustness report.
add_library(droptort_objectives STATIC
  robustness.cpp search_space.cpp subspace_objective.cpp tortuosity_objective.cpp
  chain_encoding.cpp search_objective.cpp)
target_link_libraries(droptort_objectives PUBLIC droptort_core)
droptort_precompile(droptort_objectives)
droptort_optimize_when_sanitized(droptort_objectives)
