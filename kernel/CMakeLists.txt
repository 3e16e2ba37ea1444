# The kernel, in two rooms (docs/DESIGN.md, Architecture):
#   geometry/ - dfsr_geometry: polytope, LP, MVIE, OBB, occupancy grid, min-norm point. Eigen
#               only; its include path holds only its own headers, so it cannot include the
#               roadmap's.
#   roadmap/  - dfsr_roadmap: hierarchy, decomposition and restoration, navigation graph, door
#               builder, the seams' abstract bases, the oracles. Eigen and std::thread only.
add_subdirectory(geometry)
add_subdirectory(roadmap)

# Everything the kernel offers, for code that uses both rooms.
add_library(dfsr_kernel INTERFACE)
target_link_libraries(dfsr_kernel INTERFACE dfsr_roadmap dfsr_geometry)
