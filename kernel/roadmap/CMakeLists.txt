# The roadmap room: built on the geometry room; Eigen and std::thread only.
file(GLOB DFSR_ROADMAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dfsr_roadmap STATIC ${DFSR_ROADMAP_SOURCES})
target_include_directories(dfsr_roadmap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfsr_roadmap PUBLIC dfsr_geometry Threads::Threads)
dfsr_warnings(dfsr_roadmap)
dfsr_hot_code(dfsr_roadmap)
