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
  target_link_libraries(dfsr_cgal_tests PRIVATE dfsr_cgal dfsr_kernel GTest::gtest GTest::gtest_main)
  dfsr_warnings(dfsr_cgal_tests)
  gtest_discover_tests(dfsr_cgal_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endif()
