# Navigation on the roadmap: corridor search, corridor trajectories (a small ADMM QP solver on
# CHOLMOD or Eigen's sparse LDLT), and the flight simulation with replanning. Depends on the
# kernel and variants (the registry machinery); used by bench/ and apps/.
find_library(DFSR_CHOLMOD_LIBRARY cholmod REQUIRED)
find_path(DFSR_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)

file(GLOB DFSR_PLANNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dfsr_planning STATIC ${DFSR_PLANNING_SOURCES})
target_include_directories(dfsr_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(dfsr_planning SYSTEM PRIVATE ${DFSR_CHOLMOD_INCLUDE_DIR})
target_link_libraries(dfsr_planning PUBLIC dfsr_variants PRIVATE ${DFSR_CHOLMOD_LIBRARY})
dfsr_warnings(dfsr_planning)
