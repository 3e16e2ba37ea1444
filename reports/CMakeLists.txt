# Report generation: tables (Markdown, JSON lines), build and machine context.
file(GLOB_RECURSE DFSR_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dfsr_reports STATIC ${DFSR_REPORT_SOURCES})
target_include_directories(dfsr_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfsr_reports PUBLIC dfsr_kernel PRIVATE dfsr_variants dfsr_viz nlohmann_json::nlohmann_json)
dfsr_warnings(dfsr_reports)
# Facts CaptureContext() records: the tree to ask git about (at run time, so a rebuild is not
# needed after a commit) and the flags this build uses.
# Whole arguments quoted: the flags hold spaces and the build type is wrapped in parentheses.
target_compile_definitions(dfsr_reports PRIVATE
  "DFSR_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\""
  "DFSR_BUILD_FLAGS_STR=\"${DFSR_BUILD_FLAGS} ($<CONFIG>)\"")

# The results database (results_db.cpp) on libsqlite3. The schema's one source of truth is
# reports/schema.sql: it is embedded as a string at configure time (re-run when it changes).
find_package(SQLite3 REQUIRED)
set_target_properties(SQLite::SQLite3 PROPERTIES IMPORTED_GLOBAL TRUE)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schema.sql DFSR_SCHEMA_SQL)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schema.sql)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/dfsr/reports/schema_sql.hpp
     CONTENT "// Generated from reports/schema.sql by reports/CMakeLists.txt: do not edit.\n#pragma once\nnamespace dfsr::reports {\ninline constexpr const char* kSchemaSql = R\"dfsr_schema(@DFSR_SCHEMA_SQL@)dfsr_schema\";\n}\n"
     @ONLY)
target_include_directories(dfsr_reports PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(dfsr_reports PRIVATE SQLite::SQLite3)
