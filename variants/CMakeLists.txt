# Implementations of the extension points. Heavy dependencies live here only.
file(GLOB_RECURSE DFSR_VARIANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER DFSR_VARIANT_SOURCES EXCLUDE REGEX "/src/cgal/")
add_library(dfsr_variants STATIC ${DFSR_VARIANT_SOURCES})
target_include_directories(dfsr_variants PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dfsr_variants PUBLIC dfsr_kernel)
target_link_libraries(dfsr_variants PRIVATE embree Boost::headers)
dfsr_warnings(dfsr_variants)
dfsr_hot_code(dfsr_variants)

# CGAL exact references, kept in few translation units (each takes ~25 s to compile).
file(GLOB DFSR_CGAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cgal/*.cpp)
if(DFSR_CGAL_SOURCES)
  add_library(dfsr_cgal STATIC ${DFSR_CGAL_SOURCES})
  target_include_directories(dfsr_cgal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(dfsr_cgal PUBLIC dfsr_kernel PRIVATE CGAL::CGAL)
  # The registry creates the CGAL-backed "cgal" redundancy check (dfsr_cgal must not link back).
  target_link_libraries(dfsr_variants PRIVATE dfsr_cgal)
endif()
