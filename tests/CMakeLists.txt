# The test suite. Every test carries ctest labels, so a subset runs by kind:
#   unit         fast and isolated (one class or module, small inputs)
#   oracle       checked against an exact reference (CGAL) or the roadmap's oracles
#   integration  runs the dfsr binary, a whole scenario, GNU parallel or Slurm
#   slow         takes more than about 10 s on its own
#   full         the full scenarios checked after every event: `make test-full`, not `make test`
#   threads      runs threads or child processes: what `make tsan` runs under ThreadSanitizer
#   slurm, parallel  need those tools (exit 77 = skipped without them)
# `make check` runs `-L 'unit|oracle' -LE 'slow|integration'` (the quick loop); `make test` runs
# everything but `full`. A GoogleTest file's labels are those of the executable it is listed in below.
include(GoogleTest)

# Builds every test executable: `cmake --build build --target dfsr_tests`.
add_custom_target(dfsr_tests)

# dfsr_gtest(<target> LABELS <label>... SOURCES <file>... [LIBRARIES <target>...])
# One GoogleTest executable whose discovered tests all carry LABELS.
function(dfsr_gtest target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LABELS;SOURCES;LIBRARIES")
  if(NOT arg_LABELS OR NOT arg_SOURCES)
    message(FATAL_ERROR "dfsr_gtest(${target}): LABELS and SOURCES are required")
  endif()
  add_executable(${target} ${arg_SOURCES})
  target_link_libraries(${target} PRIVATE ${arg_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    DFSR_TEST_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
  dfsr_warnings(${target})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900
                       TEST_LIST ${target}_TESTS)
  # PROPERTIES would split a list of labels into separate arguments, so the labels are set by
  # a ctest script once the discovered names are known (GoogleTest.cmake's TEST_LIST).
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  file(WRITE ${script}
       "if(${target}_TESTS)\n"
       "  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${arg_LABELS}\")\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
  set_property(GLOBAL APPEND PROPERTY DFSR_GTEST_SOURCES ${arg_SOURCES})
  add_dependencies(dfsr_tests ${target})
endfunction()

dfsr_gtest(dfsr_unit_tests LABELS unit LIBRARIES dfsr_bench dfsr_cli nlohmann_json::nlohmann_json
  SOURCES
  datasets_test.cpp
  firi_test.cpp
  fnv1a_test.cpp
  iris_test.cpp
  lp_test.cpp
  map_files_test.cpp
  map_preparation_test.cpp
  map_scenario_test.cpp
  matrix_map_test.cpp
  matrix_test.cpp
  min_norm_point_test.cpp
  bounded_flat_map_test.cpp
  mvie_test.cpp
  navigation_graph_test.cpp
  obb_fit_test.cpp
  obstacle_csv_test.cpp
  occupancy_grid_test.cpp
  polytope_test.cpp
  clip_each_test.cpp
  pooled_capacity_test.cpp
  hierarchy_test.cpp
  hull_balls_test.cpp
  centroid_depth_test.cpp
  clip_finish_test.cpp
  host_probe_test.cpp
  realtime_memory_test.cpp
  redundancy_check_test.cpp
  report_test.cpp
  reports_test.cpp
  results_db_test.cpp
  roadmap_file_test.cpp
  roadmap_test.cpp
  run_options_test.cpp
  seams_test.cpp
  seed_generator_contract_test.cpp
  row_match_test.cpp
  separated_by_a_row_test.cpp
  stabbing_index_test.cpp
  test_support_test.cpp
  variants_registry_test.cpp)
# The threaded code (worker pool, parallel polyhedronization, parallel door LPs: up to 4 threads
# on however many cores), apart so that `make tsan` compiles three test files, not the suite.
dfsr_gtest(dfsr_thread_tests LABELS unit threads LIBRARIES dfsr_bench SOURCES
  determinism_test.cpp
  polyhedronization_test.cpp
  worker_pool_test.cpp)
# Navigation (planning/): search against Floyd-Warshall, the QP solver against a brute-force
# reference on both linear solvers, corridor trajectories on random corridors (cold and warm),
# navigation results through the results database and the report.
dfsr_gtest(dfsr_planning_tests LABELS unit oracle LIBRARIES dfsr_planning dfsr_bench dfsr_viz
  SQLite::SQLite3 SOURCES
  path_search_test.cpp
  qp_solver_test.cpp
  corridor_trajectory_test.cpp
  navigation_results_test.cpp
  flight_pictures_test.cpp
  unavoidable_collision_test.cpp
  straight_escape_test.cpp
  escape_forecast_test.cpp)
# Flights on the reduced cluster map (blocked-path case, random trials): tens of seconds.
dfsr_gtest(dfsr_navigation_tests LABELS oracle integration slow LIBRARIES dfsr_bench SOURCES
  navigation_test.cpp)
# Point clouds and meshes (Open3D writes the encodings the tests read back).
dfsr_gtest(dfsr_point_cloud_tests LABELS unit LIBRARIES dfsr_datasets Open3D::Open3D SOURCES
  point_cloud_map_test.cpp)
# office1.pcd, a real Kinect scan, to an exactly safe roadmap (a few seconds). The shared data
# folder sits beside the clone; the test skips, saying so, when it is absent.
dfsr_gtest(dfsr_point_cloud_office_tests LABELS integration LIBRARIES dfsr_bench SOURCES
  point_cloud_office_test.cpp)
target_compile_definitions(dfsr_point_cloud_office_tests PRIVATE
  DFSR_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
# The dynamic benchmark on geb079.bt and office1.pcd with every event checked, and `dfsr run
# --map` / a matrix naming a map file through the binary (seconds; skips without the data).
dfsr_gtest(dfsr_map_run_tests LABELS integration oracle LIBRARIES dfsr_bench
  nlohmann_json::nlohmann_json SOURCES map_run_test.cpp)
add_dependencies(dfsr_map_run_tests dfsr)
target_compile_definitions(dfsr_map_run_tests PRIVATE DFSR_BINARY="$<TARGET_FILE:dfsr>"
  DFSR_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
# map_files_test.cpp and map_scenario_test.cpp write OctoMap trees with liboctomap itself.
target_include_directories(dfsr_unit_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(dfsr_unit_tests PRIVATE ${OCTOMAP_LIBRARIES})
# Pictures and exports (dfsr/viz): meshes read back by Open3D, VTK as text, figures by pixels.
dfsr_gtest(dfsr_viz_tests LABELS unit LIBRARIES dfsr_viz dfsr_bench Open3D::Open3D SOURCES
  viz_test.cpp)
# Every registered variant's incremental roadmap against the rebuilt one, event by event.
# The independent graph oracle and the safety oracle's candidates, with planted bugs.
dfsr_gtest(dfsr_oracle_tests LABELS oracle LIBRARIES dfsr_bench SOURCES roadmap_oracle_test.cpp
  graph_oracle_test.cpp
  keep_unchanged_pieces_test.cpp
  prior_unread_edges_test.cpp
  switches_test.cpp)
# Hostile scenes (whole-map, coincident, degenerate and non-finite obstacles, maps with nothing
# free or nothing blocked or far from the origin, seeds on voxel faces, polytopes with hundreds
# of rows): a clear refusal or a result the oracles accept, after every event (seconds).
dfsr_gtest(dfsr_hostile_tests LABELS oracle LIBRARIES dfsr_bench SOURCES hostile_scenes_test.cpp)
# CGAL exact references, apart so that CGAL's headers stay in few translation units.
if(TARGET dfsr_cgal)
  dfsr_gtest(dfsr_cgal_tests LABELS oracle LIBRARIES dfsr_cgal dfsr_variants CGAL::CGAL SOURCES
    cgal/exact_safety_test.cpp
    cgal/geometry_oracle_test.cpp
    cgal/pinned_lp_exact_test.cpp
    cgal/segment_tree_reference_test.cpp)
endif()
# The three built-in scenarios end to end with every event checked by the oracles.
dfsr_gtest(dfsr_scenario_tests LABELS oracle integration LIBRARIES dfsr_bench SOURCES
  scenario_oracle_test.cpp)
# The full scenarios under every named configuration with every event checked (tens of minutes
# on 2 cores): label `full`, which `make test` leaves out and `make test-full` runs.
dfsr_gtest(dfsr_full_scenario_tests LABELS oracle integration slow full LIBRARIES dfsr_bench SOURCES
  full_scenario_oracle_test.cpp)
dfsr_gtest(dfsr_integration_tests LABELS integration
  LIBRARIES dfsr_bench nlohmann_json::nlohmann_json SOURCES seed_comparison_test.cpp)
# `dfsr bench` and `dfsr merge` as processes: shards, resume, --force, --jobs (about 15 s).
# bench_kill_resume_test.cpp: ten SIGKILLs at seeded random points, resumed each time, end
# equal to an uninterrupted run (about 30 s).
dfsr_gtest(dfsr_bench_cli_tests LABELS integration slow
  LIBRARIES dfsr_bench nlohmann_json::nlohmann_json SOURCES
  bench_cli_test.cpp
  bench_kill_resume_test.cpp)
add_dependencies(dfsr_bench_cli_tests dfsr)
target_compile_definitions(dfsr_bench_cli_tests PRIVATE DFSR_BINARY="$<TARGET_FILE:dfsr>")
# Output faults: a full disk (a tmpfs the test mounts; skipped without root) and a read-only
# folder under `dfsr paper`, `bench` and `roadmap --out`: a clear error, never a cut file
# (about a minute on a loaded machine).
dfsr_gtest(dfsr_fault_tests LABELS integration slow LIBRARIES dfsr_bench SOURCES
  output_faults_test.cpp)
add_dependencies(dfsr_fault_tests dfsr)
target_compile_definitions(dfsr_fault_tests PRIVATE DFSR_BINARY="$<TARGET_FILE:dfsr>")
# The dfsr binary's subcommands, help and usage errors as a user meets them (a few seconds).
dfsr_gtest(dfsr_cli_tests LABELS integration LIBRARIES dfsr_bench dfsr_cli SOURCES dfsr_cli_test.cpp
  roadmap_command_test.cpp)
add_dependencies(dfsr_cli_tests dfsr)
target_compile_definitions(dfsr_cli_tests PRIVATE DFSR_BINARY="$<TARGET_FILE:dfsr>")
# `dfsr render`, mesh exports and run exports on geb079.bt and office1.pcd (about 15 s).
dfsr_gtest(dfsr_render_cli_tests LABELS integration slow LIBRARIES dfsr_bench Open3D::Open3D
  SOURCES render_command_test.cpp)
add_dependencies(dfsr_render_cli_tests dfsr dfsr_threejs)
target_compile_definitions(dfsr_render_cli_tests PRIVATE DFSR_BINARY="$<TARGET_FILE:dfsr>"
  DFSR_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
# The HTML viewer in headless Chromium (skips without chromium unless CI is set; about 40 s).
dfsr_gtest(dfsr_viewer_tests LABELS integration slow LIBRARIES dfsr_bench Open3D::Open3D SOURCES
  viewer_chromium_test.cpp)
add_dependencies(dfsr_viewer_tests dfsr dfsr_threejs)
target_compile_definitions(dfsr_viewer_tests PRIVATE DFSR_BINARY="$<TARGET_FILE:dfsr>")

# A GoogleTest file in no executable above would silently never run.
file(GLOB_RECURSE DFSR_TEST_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
get_property(DFSR_LISTED_TESTS GLOBAL PROPERTY DFSR_GTEST_SOURCES)
foreach(file IN LISTS DFSR_TEST_FILES)
  if(NOT file IN_LIST DFSR_LISTED_TESTS)
    message(FATAL_ERROR "tests/${file} is in no test executable: add it to the dfsr_gtest() "
                        "call of its labels in tests/CMakeLists.txt")
  endif()
endforeach()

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
# Options belong to subcommands (CLI11): one given to another is refused naming both.
dfsr_cli_error(wrong_subcommand "--seeds is not an option of list-scenarios \\(it is an option of compare-seeds\\)" list-scenarios --seeds 5)
dfsr_cli_error(bad_threads "--threads: expected an integer in \\[0, 1024\\], got 'two'" run --scenario cluster --threads two)
dfsr_cli_error(coverage_range "--coverage: expected a finite number in \\(0, 1\\], got '1.5'" paper --coverage 1.5)
add_test(NAME cli.list_variants COMMAND $<TARGET_FILE:dfsr> list-variants)
set_tests_properties(cli.list_variants PROPERTIES PASS_REGULAR_EXPRESSION "prior.*skip_opposite")
add_test(NAME cli.help COMMAND $<TARGET_FILE:dfsr> --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "Usage: dfsr \\[OPTIONS\\] SUBCOMMAND")
# The profiling tool's per-event counters add up to its totals.
add_test(NAME cli.event_profile_per_event
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/event_profile_per_event.sh
                 $<TARGET_FILE:dfsr_event_profile>)
set_tests_properties(cli.event_profile_per_event PROPERTIES LABELS integration)
# The seed-generator comparison: an unknown scenario names the valid ones; its test parses JSON.
dfsr_cli_error(compare_seeds_unknown_scenario "nope.*cluster" compare-seeds --scenario nope)
# Capability refusals: a combination the seams rule out names the reason before any work.
dfsr_cli_error(refused_door_reuse "reuses largest-ball doors.*centroid" run --scenario cluster --door centroid)
dfsr_cli_error(refused_door_reuse_paper "reuses largest-ball doors.*centroid" paper --configs default,paper --door centroid --scenarios cluster)
dfsr_cli_error(bench_refused_cell "incompatible_matrix.json: 'configs\\[1\\]' configuration door=centroid cannot run: graph updater .*reuses largest-ball doors" bench ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/incompatible_matrix.json --list)
dfsr_cli_error(unknown_config "unknown configuration 'fastest'.*default" paper --configs fastest)
dfsr_cli_error(unknown_query "unknown query variant 'rays'.*box" run --scenario cluster --query rays)
# `dfsr roadmap`: a map it cannot read names the file and the problem, and writes nothing.
dfsr_cli_error(roadmap_unknown_format "bad_matrix.json': unknown map format '.json'; supported: .bt" roadmap --map ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/bad_matrix.json --out /tmp/dfsr_cli_unused.json)
dfsr_cli_error(roadmap_garbage_map "garbage.bt.*not an OctoMap tree" roadmap --map ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/garbage.bt --out /tmp/dfsr_cli_unused.json)
# Benchmark matrices (`dfsr bench`) and the results database (`dfsr merge`); the end-to-end
# test (bench_cli_test.cpp) runs the dfsr binary on bench/configs/smoke.json.
set(DFSR_SMOKE ${CMAKE_SOURCE_DIR}/bench/configs/smoke.json)
# Scratch databases in the build folder (other checkouts' builds must not share them), emptied
# before the tests that write them.
set(DFSR_CLI_SCRATCH ${CMAKE_CURRENT_BINARY_DIR}/cli_scratch)
add_test(NAME cli.scratch COMMAND bash -c "rm -rf '${DFSR_CLI_SCRATCH}' && mkdir -p '${DFSR_CLI_SCRATCH}'")
set_tests_properties(cli.scratch PROPERTIES FIXTURES_SETUP dfsr_cli_scratch)
dfsr_cli_error(bench_no_matrix "bench: MATRIX is required" bench)
dfsr_cli_error(bench_missing_matrix "cannot open matrix file /nonexistent.json" bench /nonexistent.json)
dfsr_cli_error(bench_bad_matrix "bad_matrix.json: 'colour' is not a known key" bench ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/bad_matrix.json --list)
dfsr_cli_error(bench_bad_shard "K must be in \\[0, N\\)" bench ${DFSR_SMOKE} --shard 3/3)
dfsr_cli_error(bench_cell_out_of_range "--cell 99: matrix smoke has 27 cells" bench ${DFSR_SMOKE} --cell 99 --db ${DFSR_CLI_SCRATCH}/unused.db)
dfsr_cli_error(bench_unknown_option "unknown option '--fast'" bench ${DFSR_SMOKE} --fast)
dfsr_cli_error(bench_exclusive "--list excludes --cell" bench ${DFSR_SMOKE} --list --cell 1)
dfsr_cli_error(bench_not_a_db "garbage.bt is not an SQLite database" bench ${DFSR_SMOKE} --cell 0 --db ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/garbage.bt)
dfsr_cli_error(merge_usage "merge: IN is required" merge ${DFSR_CLI_SCRATCH}/unused.db)
dfsr_cli_error(merge_missing_input "/nonexistent.db does not exist" merge ${DFSR_CLI_SCRATCH}/unused.db /nonexistent.db)
dfsr_cli_error(merge_garbage_input "garbage.bt:1" merge ${DFSR_CLI_SCRATCH}/merge_unused.db ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/garbage.bt)
set_tests_properties(cli.bench_cell_out_of_range cli.merge_usage cli.merge_missing_input
                     cli.merge_garbage_input PROPERTIES FIXTURES_REQUIRED dfsr_cli_scratch)
add_test(NAME cli.bench_list COMMAND $<TARGET_FILE:dfsr> bench ${DFSR_SMOKE} --list --db /nonexistent/dfsr.db)
set_tests_properties(cli.bench_list PROPERTIES PASS_REGULAR_EXPRESSION "27 cells in matrix smoke, 0 stored")
# Child processes with 4 threads each (polyhedronization and door LPs) on however many cores:
# the ThreadSanitizer job (`make tsan`) runs this one with the threaded unit tests.
add_test(NAME cli.bench_threads COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_jobs.sh
         $<TARGET_FILE:dfsr> ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/threads_matrix.json
         ${DFSR_CLI_SCRATCH}/threads/results.db)
set_tests_properties(cli.bench_threads PROPERTIES FIXTURES_REQUIRED dfsr_cli_scratch TIMEOUT 600)

# `dfsr report` errors; the matrix beyond one machine (GNU parallel, a single-node Slurm
# cluster started by the test), each compared with a local run. Exit 77 = skipped.
dfsr_cli_error(report_no_db "no such database file" report /nonexistent/results.db)
dfsr_cli_error(report_semicolon "';' is not allowed" report /nonexistent/results.db --where "1$<SEMICOLON> DROP TABLE runs")
dfsr_cli_error(report_bad_baseline "no variant of any seam" report /nonexistent/results.db --baseline nope)
add_test(NAME parallel.gnu_parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/parallel/gnu_parallel.sh $<TARGET_FILE:dfsr> ${CMAKE_SOURCE_DIR})
set_tests_properties(parallel.gnu_parallel PROPERTIES LABELS "integration;slow;parallel" TIMEOUT 400 SKIP_RETURN_CODE 77 PROCESSORS 2)
add_test(NAME slurm.integration
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_integration.sh $<TARGET_FILE:dfsr> ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm.integration PROPERTIES LABELS "integration;slow;slurm" TIMEOUT 400 SKIP_RETURN_CODE 77 PROCESSORS 2)

# One iteration of every micro-benchmark (Google Benchmark 1.7.1 stops after the first
# iteration when --benchmark_min_time=0): they still build their inputs and run, in seconds.
if(TARGET dfsr_micro)
  add_test(NAME micro.one_iteration COMMAND $<TARGET_FILE:dfsr_micro> --benchmark_min_time=0)
  set_tests_properties(micro.one_iteration PROPERTIES LABELS integration TIMEOUT 120
                       FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endif()

# The command-line tests above run the dfsr binary: integration tests. Every test of this file
# needs a label (the GoogleTest ones get theirs from dfsr_gtest).
get_property(DFSR_SCRIPT_TESTS DIRECTORY PROPERTY TESTS)
foreach(test IN LISTS DFSR_SCRIPT_TESTS)
  if(test STREQUAL "cli.bench_threads")
    set_tests_properties(${test} PROPERTIES LABELS "integration;threads")
  elseif(test MATCHES "^cli\\.")
    set_tests_properties(${test} PROPERTIES LABELS integration)
  endif()
  get_test_property(${test} LABELS labels)
  if(NOT labels)
    message(FATAL_ERROR "test ${test} has no ctest label (tests/CMakeLists.txt)")
  endif()
endforeach()
