# Pluggable optimizers and the one evaluator they share (docs/model.md#objectives-and-search).
# Debian ships the C++ build of NLopt (libnlopt_cxx, target NLopt::nlopt_cxx) beside the C one.
find_package(NLopt CONFIG REQUIRED PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)
# pagmo2 (libpagmo-dev): population-based optimizers; its headers pull in Boost.
find_package(Pagmo CONFIG REQUIRED)
add_library(droptort_search STATIC
  eval_record.cpp evaluator.cpp local_search.cpp multi_start.cpp nlopt_optimizer.cpp pagmo_optimizer.cpp pagmo_problem.cpp
  random_search.cpp registry.cpp search_config.cpp search_checkpoint.cpp best_file.cpp search_session.cpp
  beam_search.cpp map_elites.cpp path_guided.cpp ramp_search.cpp)
target_link_libraries(droptort_search PUBLIC droptort_objectives PRIVATE NLopt::nlopt_cxx Pagmo::pagmo)
droptort_precompile(droptort_search)
