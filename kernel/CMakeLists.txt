# The geometry kernel and roadmap core. Depends on Eigen only (by design: see docs/DESIGN.md).
file(GLOB_RECURSE DFSR_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dfsr_kernel STATIC ${DFSR_KERNEL_SOURCES})
target_include_directories(dfsr_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfsr_kernel PUBLIC Eigen3::Eigen Threads::Threads)
dfsr_warnings(dfsr_kernel)
