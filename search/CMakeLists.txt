# Pluggable optimizers and the shared evaluator (DESIGN §4); filled by the search-layer issue.
add_library(droptort_search INTERFACE)
target_link_libraries(droptort_search INTERFACE droptort_objectives)
