add_library(droptort_core STATIC
  collisions.cpp constraints.cpp droplet.cpp forces.cpp grain_grid.cpp integrator.cpp json_io.cpp
  json_object.cpp media_generators.cpp medium.cpp sim_params.cpp simulation.cpp traversal.cpp
  union_area.cpp)
target_include_directories(droptort_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(droptort_core PUBLIC TBB::tbb nlohmann_json::nlohmann_json)
