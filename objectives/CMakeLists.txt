# What a search maximizes (DESIGN §4). The Objective interface and the single / robust
# tortuosity objectives come with the search-layer issue; until then this is the core's view.
add_library(droptort_objectives INTERFACE)
target_link_libraries(droptort_objectives INTERFACE droptort_core)
