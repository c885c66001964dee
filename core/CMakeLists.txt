add_library(droptort_core STATIC
  batch_simulation.cpp collisions.cpp constraints.cpp droplet.cpp droplet_batch.cpp forces.cpp
  droplet_recording.cpp grain_grid.cpp integrator.cpp json_io.cpp json_object.cpp media_generators.cpp medium.cpp
  sim_params.cpp simd_isa.cpp simulation.cpp traversal.cpp union_area.cpp nearest_name.cpp settings_table.cpp json_file.cpp version.cpp
  batch_kernel_sse2.cpp batch_kernel_avx2.cpp batch_kernel_avx512.cpp)
# Inside the tree headers are "core/...", "search/..."; installed they are under
# include/droptort, reachable as <droptort/search/search_session.hpp> too.
target_include_directories(droptort_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/droptort>)
target_link_libraries(droptort_core PUBLIC TBB::tbb nlohmann_json::nlohmann_json)
set_source_files_properties(version.cpp PROPERTIES COMPILE_DEFINITIONS
  "DROPTORT_VERSION=\"${PROJECT_VERSION}\";DROPTORT_GIT_HASH=\"${DROPTORT_GIT_HASH}\"")

# The batch kernel, once per instruction set, chosen at run time (core/simd_isa.cpp), so the
# portable release build runs AVX-512 where the CPU has it. -fopenmp-simd enables the lane
# loops' '#pragma omp simd' without the OpenMP runtime. No flag here changes a result:
# -ffp-contract=off stays in force (-mavx512f alone would allow FMA instructions, but only
# contraction emits them), and vector + - * / sqrt round exactly as scalar ones.
# -fno-trapping-math: the kernel never reads floating-point exception flags, and without this
# GCC will not if-convert the lane loops whose selects it has sunk into branches (it treats
# every FP operation as possibly trapping). It changes no value: rounding, NaN and signed-zero
# semantics stay IEEE (that is -ffinite-math-only, -fno-signed-zeros, -fassociative-math,
# none of which is used), and tests/test_batch_kernel.cpp checks every instruction set's bits.
# Every library parses nlohmann-json and the standard headers once per target, not once per file
# (CMakeLists.txt: droptort_precompile); the kernel's files, compiled with their own instruction
# sets, parse their own.
droptort_precompile(droptort_core)
droptort_optimize_when_sanitized(droptort_core)
set_source_files_properties(batch_kernel_sse2.cpp batch_kernel_avx2.cpp batch_kernel_avx512.cpp
                            PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
set_source_files_properties(batch_kernel_sse2.cpp PROPERTIES COMPILE_OPTIONS "${DROPTORT_LANE_LOOP_FLAGS}")
set_source_files_properties(batch_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "${DROPTORT_LANE_LOOP_FLAGS};-mavx2")
set_source_files_properties(batch_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS
  "${DROPTORT_LANE_LOOP_FLAGS};-mavx512f;-mavx512dq;-mavx512vl;-mavx512bw;-mprefer-vector-width=512")
