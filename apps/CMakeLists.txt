# The command-line tool `dfsr` (CLI11, header-only: Debian's libcli11-dev).
find_package(CLI11 2.1 CONFIG REQUIRED)
file(GLOB DFSR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dfsr ${DFSR_APP_SOURCES})
target_link_libraries(dfsr PRIVATE dfsr_bench CLI11::CLI11)
target_compile_definitions(dfsr PRIVATE DFSR_VERSION="${PROJECT_VERSION}")
dfsr_warnings(dfsr)
