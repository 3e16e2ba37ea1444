# Map generators, map loaders, dynamic-obstacle motion, scenario definitions.
file(GLOB_RECURSE DFSR_DATASET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dfsr_datasets STATIC ${DFSR_DATASET_SOURCES})
target_include_directories(dfsr_datasets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(dfsr_datasets SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(dfsr_datasets PUBLIC dfsr_kernel PRIVATE ${OCTOMAP_LIBRARIES} nlohmann_json::nlohmann_json
                      Open3D::Open3D)
target_compile_definitions(dfsr_datasets PRIVATE
  DFSR_DEFAULT_GEB079="/usr/share/doc/liboctomap-dev/examples/data/geb079.bt")
dfsr_warnings(dfsr_datasets)
