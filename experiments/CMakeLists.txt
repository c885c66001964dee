add_library(droptort_experiments STATIC
  archive_output.cpp
  best_file.cpp cli.cpp compare.cpp compare_command.cpp compare_config.cpp ctrl_c.cpp ioh_output.cpp file_io.cpp fits.cpp generate_command.cpp medium_options.cpp
  progress_line.cpp render.cpp
  search_command.cpp search_config.cpp simulate_command.cpp statistics.cpp sweep.cpp sweep_command.cpp sweep_config.cpp
  version.cpp)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(droptort_experiments PUBLIC droptort_search CLI11::CLI11 PkgConfig::CAIRO Eigen3::Eigen)
target_sources(droptort_experiments PRIVATE search_checkpoint.cpp compare_checkpoint.cpp)
target_compile_definitions(droptort_experiments PRIVATE
  DROPTORT_VERSION="${PROJECT_VERSION}" DROPTORT_GIT_HASH="${DROPTORT_GIT_HASH}")

add_executable(droptort main.cpp)
target_link_libraries(droptort PRIVATE droptort_experiments)

if(DROPTORT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
