# Report generation: tables (Markdown, JSON lines), build and machine context.
file(GLOB_RECURSE DFSR_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dfsr_reports STATIC ${DFSR_REPORT_SOURCES})
target_include_directories(dfsr_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfsr_reports PUBLIC dfsr_kernel PRIVATE nlohmann_json::nlohmann_json)
dfsr_warnings(dfsr_reports)
# Facts CaptureContext() records: the tree to ask git about (at run time, so a rebuild is not
# needed after a commit) and the flags this build uses.
# Whole arguments quoted: the flags hold spaces and the build type is wrapped in parentheses.
target_compile_definitions(dfsr_reports PRIVATE
  "DFSR_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\""
  "DFSR_BUILD_FLAGS_STR=\"${DFSR_BUILD_FLAGS} ($<CONFIG>)\"")
