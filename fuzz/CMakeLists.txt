# libFuzzer targets, one per JSON loader: fuzz_<name>.cpp with seeds in corpus/<name>/.
# A new loader is one more name here, its fuzz_<name>.cpp (one DROPTORT_FUZZ_JSON line) and
# a seed folder; scripts/fuzz.sh runs every target listed here.
set(DROPTORT_FUZZ_TARGETS
  medium params search_config sweep_config best_file eval_record search_checkpoint sweep_checkpoint
  compare_config compare_checkpoint)
foreach(name ${DROPTORT_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE droptort_experiments)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# The list for scripts/fuzz.sh.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${DROPTORT_FUZZ_TARGETS}")
