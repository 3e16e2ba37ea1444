# libFuzzer targets (DFSR_FUZZ=ON, clang; `make fuzz` builds and runs them in build-asan/).
# One target per reader or parser dfsr owns; each links only the library it fuzzes. The run
# script fuzz/run.sh gives each a time budget, seeds and dictionary, and fails on a crash.
add_custom_target(dfsr_fuzzers)

# dfsr_fuzzer(<name> <library>...): fuzz/<name>_fuzzer.cpp linked with libFuzzer's main.
function(dfsr_fuzzer name)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE ${ARGN})
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name}_fuzzer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  dfsr_warnings(${name}_fuzzer)
  add_dependencies(dfsr_fuzzers ${name}_fuzzer)
endfunction()

dfsr_fuzzer(octomap dfsr_datasets)
dfsr_fuzzer(voxel_file dfsr_datasets)
dfsr_fuzzer(roadmap_file dfsr_datasets)
dfsr_fuzzer(point_cloud dfsr_datasets)
dfsr_fuzzer(pcd_header dfsr_datasets)
# The PCD check is internal to dfsr_datasets (datasets/src/pcd_header.hpp).
target_include_directories(pcd_header_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/datasets/src)
dfsr_fuzzer(variant_spec dfsr_variants)
dfsr_fuzzer(results_json dfsr_reports)
dfsr_fuzzer(navigation_json dfsr_reports)
dfsr_fuzzer(matrix dfsr_bench)

# The generated seeds (fuzz/make_seeds.cpp): written with dfsr's writers and liboctomap.
add_executable(dfsr_fuzz_seeds make_seeds.cpp)
target_link_libraries(dfsr_fuzz_seeds PRIVATE dfsr_datasets dfsr_variants ${OCTOMAP_LIBRARIES})
target_include_directories(dfsr_fuzz_seeds SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
dfsr_warnings(dfsr_fuzz_seeds)
add_dependencies(dfsr_fuzzers dfsr_fuzz_seeds)
