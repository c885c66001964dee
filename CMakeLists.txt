cmake_minimum_required(VERSION 3.25)
project(droptort VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DROPTORT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DROPTORT_NATIVE "Tune for the build machine's instruction set (-march=native)" OFF)
option(DROPTORT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DROPTORT_BUILD_BENCH "Build droptort_bench (Google Benchmark)" ON)
option(DROPTORT_FUZZ "Build the libFuzzer targets of fuzz/ (clang; instruments the whole library)" OFF)

# The Python module (python/): ON when pybind11 and Python's headers are found, never with the
# sanitizers (ASan's runtime and a Python interpreter do not mix).
set(_droptort_python_default OFF)
if(NOT DROPTORT_SANITIZE AND NOT DROPTORT_FUZZ)
  # Debian's interpreter, the one python3-numpy, python3-pytest and python3-matplotlib belong to,
  # unless -DPython3_EXECUTABLE=... names another (a venv, say); not whatever python3 is first on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
    if(pybind11_FOUND)
      set(_droptort_python_default ON)
    endif()
  endif()
endif()
option(DROPTORT_BUILD_PYTHON "Build the Python module droptort (pybind11)" ${_droptort_python_default})
if(DROPTORT_BUILD_PYTHON)
  # The static libraries are linked into a shared module.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
elseif(NOT DROPTORT_SANITIZE AND NOT DROPTORT_FUZZ)
  message(STATUS "droptort: the Python module is not built: it needs pybind11 (pybind11-dev) and Python's "
                 "headers (python3-dev); scripts/deps.sh installs them")
endif()

# Results must not depend on the instruction set or the optimiser's choices:
# FMA contraction changes the bits of every force evaluation, so it is off in every build.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-math-errno)
if(DROPTORT_NATIVE)
  add_compile_options(-march=native)
endif()
if(DROPTORT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The sanitizer suite spends its run time in the simulation (core, objectives) and its build time
# in the rest. The debug preset compiles at -O0 (half the compile time of -O1 for the CLI and the
# tests); these two libraries are optimized there, so that the suite's droplets run at -O1 speed.
function(droptort_optimize_when_sanitized target)
  if(DROPTORT_SANITIZE OR DROPTORT_FUZZ)
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()
# The glue (the command line, its outputs, the Python bindings, the tests) runs for a negligible
# share of any job (the simulation and the searches are core, objectives and search) but is most
# of the release build's compile time: in release it is compiled at -O1, whose back end is about a
# third faster. IEEE semantics and -ffp-contract=off hold at every level: no result's bits change.
function(droptort_glue target)
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()
if(DROPTORT_FUZZ)
  # Coverage instrumentation for the libraries, so the fuzzers see inside the loaders; not for the
  # simulation and the searches, which no fuzz target reaches (fuzz/coverage_ignorelist.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined
                      -fsanitize-coverage-ignorelist=${CMAKE_SOURCE_DIR}/fuzz/coverage_ignorelist.txt)
  add_link_options(-fsanitize=address,undefined)
endif()

# Precompiled headers for a target's files: nlohmann-json and the standard headers every file
# includes, plus 'extra' (gtest, CLI11): they are parsed once per target instead of once per file,
# which is most of the build's time in the libraries and tests. A result's bits do not depend on it.
# The presets also build in unity batches (CMAKE_UNITY_BUILD: up to 8 of a target's files
# compiled as one translation unit), which parses and instantiates the templates they share once
# per batch; the kernel's files and version.cpp, which carry their own flags, stay alone. So the
# helpers in a file's anonymous namespace must not share a name with another file's of the same
# target (a shared helper belongs in a header). Results do not depend on it: inlining across
# files cannot change a bit under -ffp-contract=off.
option(DROPTORT_PCH "Precompile the common headers of each target" ON)
function(droptort_precompile target)
  if(DROPTORT_PCH)
    target_precompile_headers(${target} PRIVATE <nlohmann/json.hpp> <algorithm> <cmath> <filesystem> <functional>
                              <map> <memory> <optional> <string> <vector> ${ARGN})
  endif()
endfunction()

find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# MPI (experiments/mpi/): compiled in when found; the binary still runs without mpirun exactly
# as without MPI. Only MPI's C API is used (no deprecated C++ bindings).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
option(DROPTORT_MPI "Distribute sweeps, comparisons and searches over MPI ranks" ${MPI_CXX_FOUND})

# Git hash for provenance in written files.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE DROPTORT_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DROPTORT_GIT_HASH)
  set(DROPTORT_GIT_HASH "unknown")
else()
  # A commit moves HEAD's ref, not HEAD itself: both make the build configure again, so an
  # incremental build never writes a stale hash into its provenance.
  execute_process(COMMAND git rev-parse --symbolic-full-name HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE droptort_git_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  foreach(name HEAD packed-refs ${droptort_git_ref})
    execute_process(COMMAND git rev-parse --path-format=absolute --git-path ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE droptort_git_file OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(droptort_git_file AND EXISTS "${droptort_git_file}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${droptort_git_file}")
    endif()
  endforeach()
endif()

# Lane loops ('#pragma omp simd'), as the batch kernel (core/CMakeLists.txt, which says why no
# flag here changes a value) and BM_divider compile them: -fopenmp-simd without the OpenMP
# runtime, -fno-trapping-math so that GCC if-converts their selects. clang at the debug
# preset's -O1 does not vectorize every such loop and says so per loop: a missed optimisation in
# a build that is not about speed, not a fault.
set(DROPTORT_LANE_LOOP_FLAGS -fopenmp-simd -fno-trapping-math)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  list(APPEND DROPTORT_LANE_LOOP_FLAGS -Wno-pass-failed)
endif()

add_subdirectory(core)
add_subdirectory(objectives)
add_subdirectory(search)
add_subdirectory(experiments)
if(DROPTORT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# `cmake --install`: the droptort executable, the libraries, their headers and a CMake package,
# so that find_package(droptort) gives droptort::core, ::objectives, ::search, ::experiments
# (examples/cpp is such a consumer).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS droptort_core droptort_objectives droptort_search droptort_experiments EXPORT droptortTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS droptort RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir core objectives search experiments)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/droptort/${dir}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.inl")
endforeach()
set_target_properties(droptort_core PROPERTIES EXPORT_NAME core)
set_target_properties(droptort_objectives PROPERTIES EXPORT_NAME objectives)
set_target_properties(droptort_search PROPERTIES EXPORT_NAME search)
set_target_properties(droptort_experiments PROPERTIES EXPORT_NAME experiments)
install(EXPORT droptortTargets NAMESPACE droptort:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/droptort)
configure_package_config_file(cmake/droptortConfig.cmake.in ${CMAKE_BINARY_DIR}/droptortConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/droptort)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/droptortConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/droptortConfig.cmake ${CMAKE_BINARY_DIR}/droptortConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/droptort)

if(DROPTORT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DROPTORT_FUZZ)
  add_subdirectory(fuzz)
endif()
