# The command-line tool `dfsr` (CLI11, header-only: Debian's libcli11-dev). Its subcommands are
# the library dfsr_cli, so tests can check the option handling without a process.
find_package(CLI11 2.1 CONFIG REQUIRED)
file(GLOB DFSR_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM DFSR_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/dfsr.cpp)
add_library(dfsr_cli STATIC ${DFSR_CLI_SOURCES})
target_include_directories(dfsr_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dfsr_cli PUBLIC dfsr_bench dfsr_viz CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
dfsr_warnings(dfsr_cli)

add_executable(dfsr dfsr.cpp)
target_link_libraries(dfsr PRIVATE dfsr_cli)
target_compile_definitions(dfsr PRIVATE DFSR_VERSION="${PROJECT_VERSION}")
dfsr_warnings(dfsr)
