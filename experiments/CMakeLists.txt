# The droptort command line and what its commands need, grouped by capability:
#   cli/      the command line itself: parsing, the small commands, Ctrl-C, progress
#   sweep/    droptort sweep: porosity sweeps and the fits of Fig. 4
#   compare/  droptort compare: optimizer comparisons, their checkpoint and statistics
#   search/   droptort search: its config, checkpoint and resume
#   output/   files and pictures: atomic writes, best.json, Cairo rendering, archives, IOHprofiler
#   atlas/    droptort atlas: the max-tortuosity atlas over porosity, radius, boundary and gap
#   mpi/      the work of sweep, compare, search and atlas spread over MPI ranks (when built with MPI)
add_library(droptort_experiments STATIC
  cli/cli.cpp cli/ctrl_c.cpp cli/generate_command.cpp cli/medium_options.cpp cli/progress_line.cpp
  cli/simulate_command.cpp cli/reference_command.cpp
  sweep/convergence.cpp sweep/fits.cpp sweep/sweep.cpp sweep/sweep_command.cpp sweep/sweep_config.cpp
  sweep/variant_summary.cpp
  compare/compare.cpp compare/compare_checkpoint.cpp compare/compare_command.cpp compare/compare_config.cpp
  compare/statistics.cpp
  search/search_command.cpp search/search_folder.cpp
  atlas/atlas.cpp atlas/atlas_command.cpp
  output/archive_output.cpp output/file_io.cpp output/ioh_output.cpp output/render.cpp
  mpi/candidates_over_ranks.cpp mpi/mpi_session.cpp mpi/work_farm.cpp)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(droptort_experiments PUBLIC droptort_search CLI11::CLI11 PkgConfig::CAIRO Eigen3::Eigen)
droptort_precompile(droptort_experiments <CLI/CLI.hpp>)
droptort_glue(droptort_experiments)
if(DROPTORT_MPI)
  target_link_libraries(droptort_experiments PUBLIC MPI::MPI_CXX)
  target_compile_definitions(droptort_experiments PRIVATE DROPTORT_MPI=1)
endif()

add_executable(droptort cli/main.cpp)
target_link_libraries(droptort PRIVATE droptort_experiments)
droptort_glue(droptort)

if(DROPTORT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
