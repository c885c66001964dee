find_package(GTest REQUIRED)
add_executable(droptort_tests
  test_free_fall.cpp test_collisions.cpp test_media.cpp test_union_area.cpp test_json.cpp
  test_determinism.cpp test_cli.cpp test_search.cpp test_search_cli.cpp test_fits.cpp test_sweep_cli.cpp
  test_batch_kernel.cpp test_pagmo.cpp test_compare.cpp test_structure_search.cpp test_convergence.cpp
  test_presets.cpp test_session.cpp test_atlas.cpp test_exact_savings.cpp test_racing.cpp
  test_droplet_recording.cpp)
target_link_libraries(droptort_tests PRIVATE droptort_experiments GTest::gtest_main)
droptort_precompile(droptort_tests <gtest/gtest.h>)
droptort_glue(droptort_tests)
target_compile_definitions(droptort_tests PRIVATE DROPTORT_EXE="$<TARGET_FILE:droptort>"
  DROPTORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # test_presets reads the committed presets
add_dependencies(droptort_tests droptort)
target_sources(droptort_tests PRIVATE test_hostile_inputs.cpp)
if(DROPTORT_SANITIZE OR DROPTORT_FUZZ)
  # Tests that measure what a search achieves (dozens of searches) run in the release suite only.
  target_compile_definitions(droptort_tests PRIVATE DROPTORT_SANITIZED=1)
endif()
include(GoogleTest)
gtest_discover_tests(droptort_tests DISCOVERY_TIMEOUT 60)

# droptort under mpirun, in the release suite only: the sanitizer build adds several minutes
# to CI for the same protocol code, and LSan reports libmpi's, PMIx's and hwloc's allocations
# that live until exit (they are not ours to free).
if(DROPTORT_MPI AND NOT DROPTORT_SANITIZE AND NOT DROPTORT_FUZZ AND MPIEXEC_EXECUTABLE)
  add_executable(droptort_mpi_tests test_mpi.cpp)
  target_link_libraries(droptort_mpi_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(droptort_mpi_tests PRIVATE DROPTORT_EXE="$<TARGET_FILE:droptort>"
                             DROPTORT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(droptort_mpi_tests droptort)
  droptort_glue(droptort_mpi_tests)
  gtest_discover_tests(droptort_mpi_tests DISCOVERY_TIMEOUT 60)
endif()

# The library as a package: install it, build examples/cpp against the install tree, run it
# (release builds only: a consumer of the sanitized libraries would need their runtime flags).
if(NOT DROPTORT_SANITIZE AND NOT DROPTORT_FUZZ)
  add_test(NAME Consumer.ACppProgramBuildsAgainstTheInstallTreeAndPlugsInAnOptimizer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()

add_executable(droptort_alloc_tests test_allocations.cpp)
target_link_libraries(droptort_alloc_tests PRIVATE droptort_core GTest::gtest_main)
droptort_glue(droptort_alloc_tests)
gtest_discover_tests(droptort_alloc_tests DISCOVERY_TIMEOUT 60)
