# GoogleTest suite. Fast tests in dfsr_tests; CGAL-backed oracle tests in dfsr_cgal_tests
# (separate, so CGAL's headers stay in few translation units).
include(GoogleTest)
file(GLOB DFSR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(dfsr_tests ${DFSR_TEST_SOURCES})
target_link_libraries(dfsr_tests PRIVATE dfsr_bench GTest::gtest GTest::gtest_main)
target_compile_definitions(dfsr_tests PRIVATE
  DFSR_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data"
  DFSR_TEST_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
dfsr_warnings(dfsr_tests)
gtest_discover_tests(dfsr_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

file(GLOB DFSR_CGAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cgal/*_test.cpp)
if(DFSR_CGAL_TEST_SOURCES)
  add_executable(dfsr_cgal_tests ${DFSR_CGAL_TEST_SOURCES})
  target_link_libraries(dfsr_cgal_tests PRIVATE dfsr_cgal dfsr_variants dfsr_kernel GTest::gtest GTest::gtest_main)
  dfsr_warnings(dfsr_cgal_tests)
  gtest_discover_tests(dfsr_cgal_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endif()

# The command-line tool: bad input is a clear error and a non-zero exit, never a crash.
function(dfsr_cli_error name regex)
  add_test(NAME cli.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.sh "${regex}"
                                    $<TARGET_FILE:dfsr> ${ARGN})
endfunction()
dfsr_cli_error(no_command "no command given" )
dfsr_cli_error(unknown_command "unknown command 'fly'" fly)
dfsr_cli_error(unknown_option "unknown option '--bogus'" paper --bogus)
dfsr_cli_error(unknown_scenario "nowhere.*cluster" run --scenario nowhere)
dfsr_cli_error(missing_map "/nonexistent/geb079.bt" run --scenario real --real-map /nonexistent/geb079.bt)
dfsr_cli_error(garbage_map "garbage.bt" run --scenario real --real-map ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/garbage.bt)
dfsr_cli_error(nan_coverage "--coverage: expected a finite number" run --scenario cluster --coverage nan)
dfsr_cli_error(zero_scale "scale" run --scenario cluster --scale 0)
dfsr_cli_error(unknown_variant "unknown stabbing variant 'nope'.*brute" run --scenario cluster --stabbing nope)
dfsr_cli_error(bad_parameter "skip_opposite" run --scenario cluster --graph-update "prior(skip_opposite=2)")
dfsr_cli_error(bad_seed "--seed: expected an integer" run --scenario cluster --seed -4)
add_test(NAME cli.list_variants COMMAND $<TARGET_FILE:dfsr> list-variants)
set_tests_properties(cli.list_variants PROPERTIES PASS_REGULAR_EXPRESSION "prior.*skip_opposite")
add_test(NAME cli.help COMMAND $<TARGET_FILE:dfsr> --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "dfsr paper")
# The seed-generator comparison: an unknown scenario names the valid ones; its test parses JSON.
dfsr_cli_error(compare_seeds_unknown_scenario "nope.*cluster" compare-seeds --scenario nope)
target_link_libraries(dfsr_tests PRIVATE nlohmann_json::nlohmann_json)
# Capability refusals: a combination the seams rule out names the reason before any work.
dfsr_cli_error(refused_door_reuse "reuses largest-ball doors.*centroid" run --scenario cluster --door centroid)
dfsr_cli_error(refused_door_reuse_paper "reuses largest-ball doors.*centroid" paper --configs default,paper --door centroid --scenarios cluster)
dfsr_cli_error(bench_refused_cell "incompatible_matrix.json: 'configs\\[1\\]' configuration door=centroid cannot run: graph updater .*reuses largest-ball doors" bench ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/incompatible_matrix.json --list)
dfsr_cli_error(unknown_config "unknown configuration 'fastest'.*default" paper --configs fastest)
dfsr_cli_error(unknown_query "unknown query variant 'rays'.*box" run --scenario cluster --query rays)
# Benchmark matrices (`dfsr bench`) and the results database (`dfsr merge`); the end-to-end
# test (bench_cli_test.cpp) runs the dfsr binary on bench/configs/smoke.json.
add_dependencies(dfsr_tests dfsr)
target_compile_definitions(dfsr_tests PRIVATE DFSR_BINARY="$<TARGET_FILE:dfsr>")
set(DFSR_SMOKE ${CMAKE_SOURCE_DIR}/bench/configs/smoke.json)
dfsr_cli_error(bench_no_matrix "no matrix file given" bench)
dfsr_cli_error(bench_missing_matrix "cannot open matrix file /nonexistent.json" bench /nonexistent.json)
dfsr_cli_error(bench_bad_matrix "bad_matrix.json: 'colour' is not a known key" bench ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/bad_matrix.json --list)
dfsr_cli_error(bench_bad_shard "K must be in \\[0, N\\)" bench ${DFSR_SMOKE} --shard 3/3)
dfsr_cli_error(bench_cell_out_of_range "--cell 99: matrix smoke has 27 cells" bench ${DFSR_SMOKE} --cell 99 --db /tmp/dfsr_cli_unused.db)
dfsr_cli_error(bench_unknown_option "unknown option '--fast'" bench ${DFSR_SMOKE} --fast)
dfsr_cli_error(bench_exclusive "exclude each other" bench ${DFSR_SMOKE} --list --cell 1)
dfsr_cli_error(bench_not_a_db "garbage.bt is not an SQLite database" bench ${DFSR_SMOKE} --cell 0 --db ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/garbage.bt)
dfsr_cli_error(merge_usage "usage: dfsr merge OUT.db IN" merge /tmp/dfsr_cli_unused.db)
dfsr_cli_error(merge_missing_input "/nonexistent.db does not exist" merge /tmp/dfsr_cli_unused.db /nonexistent.db)
dfsr_cli_error(merge_garbage_input "garbage.bt:1" merge /tmp/dfsr_cli_merge_unused.db ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/garbage.bt)
add_test(NAME cli.bench_list COMMAND $<TARGET_FILE:dfsr> bench ${DFSR_SMOKE} --list --db /nonexistent/dfsr.db)
set_tests_properties(cli.bench_list PROPERTIES PASS_REGULAR_EXPRESSION "27 cells in matrix smoke, 0 stored")

# `dfsr report` errors; the matrix beyond one machine (GNU parallel, a single-node Slurm
# cluster started by the test), each compared with a local run. Exit 77 = skipped.
dfsr_cli_error(report_no_db "no such database file" report /nonexistent/results.db)
dfsr_cli_error(report_semicolon "';' is not allowed" report /nonexistent/results.db --where "1$<SEMICOLON> DROP TABLE runs")
dfsr_cli_error(report_bad_baseline "no variant of any seam" report /nonexistent/results.db --baseline nope)
add_test(NAME parallel.gnu_parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/parallel/gnu_parallel.sh $<TARGET_FILE:dfsr> ${CMAKE_SOURCE_DIR})
set_tests_properties(parallel.gnu_parallel PROPERTIES LABELS parallel TIMEOUT 400 SKIP_RETURN_CODE 77 PROCESSORS 2)
add_test(NAME slurm.integration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_integration.sh $<TARGET_FILE:dfsr> ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm.integration PROPERTIES LABELS slurm TIMEOUT 400 SKIP_RETURN_CODE 77 PROCESSORS 2)
