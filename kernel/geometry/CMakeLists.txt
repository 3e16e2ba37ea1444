# The geometry room: Eigen only, no threads, no roadmap headers on its include path.
file(GLOB DFSR_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dfsr_geometry STATIC ${DFSR_GEOMETRY_SOURCES})
target_include_directories(dfsr_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfsr_geometry PUBLIC Eigen3::Eigen)
dfsr_warnings(dfsr_geometry)
dfsr_hot_code(dfsr_geometry)
