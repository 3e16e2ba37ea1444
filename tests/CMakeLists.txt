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
dfsr_cli_error(unknown_config "unknown configuration 'fastest'.*default" paper --configs fastest)
dfsr_cli_error(unknown_query "unknown query variant 'rays'.*box" run --scenario cluster --query rays)
