# Scenario runner (the timed event loop with oracle checks) and micro-benchmarks.
file(GLOB_RECURSE DFSR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dfsr_bench STATIC ${DFSR_BENCH_SOURCES})
target_include_directories(dfsr_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfsr_bench PUBLIC dfsr_variants dfsr_datasets dfsr_reports dfsr_planning)
target_link_libraries(dfsr_bench PRIVATE nlohmann_json::nlohmann_json)
dfsr_warnings(dfsr_bench)

if(DFSR_BUILD_BENCH)
  file(GLOB DFSR_MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp)
  if(DFSR_MICRO_SOURCES)
    add_executable(dfsr_micro ${DFSR_MICRO_SOURCES})
    target_link_libraries(dfsr_micro PRIVATE dfsr_bench benchmark::benchmark)
    dfsr_warnings(dfsr_micro)
  endif()
endif()

# The soak (`make soak`): 100 000 events on cluster, RSS growth bounded; not part of ctest.
# dfsr_soak_lsan is the same program with LeakSanitizer's runtime linked in (it interposes
# malloc, so the Release libraries need no rebuild): it fails at exit if anything leaked.
add_executable(dfsr_soak ${CMAKE_CURRENT_SOURCE_DIR}/soak/soak.cpp)
target_link_libraries(dfsr_soak PRIVATE dfsr_bench)
dfsr_warnings(dfsr_soak)
if(NOT DFSR_SANITIZE)  # ASan builds detect leaks already.
  add_executable(dfsr_soak_lsan ${CMAKE_CURRENT_SOURCE_DIR}/soak/soak.cpp)
  target_link_libraries(dfsr_soak_lsan PRIVATE dfsr_bench)
  target_link_options(dfsr_soak_lsan PRIVATE -fsanitize=leak)
  dfsr_warnings(dfsr_soak_lsan)
endif()

# The event loop of one scenario on one (cached) polyhedronization, for profilers
# (docs/MEASUREMENTS.md); not part of ctest.
add_executable(dfsr_event_profile ${CMAKE_CURRENT_SOURCE_DIR}/profile/event_profile.cpp)
target_link_libraries(dfsr_event_profile PRIVATE dfsr_bench)
dfsr_warnings(dfsr_event_profile)
