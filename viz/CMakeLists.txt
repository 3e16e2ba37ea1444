# Pictures and exports of roadmaps and runs: the scene model, PLY/OBJ meshes, VTK time series,
# a software rasteriser with PNG output (libpng), and the HTML viewer (three.js from npm).
find_package(PNG REQUIRED)
file(GLOB DFSR_VIZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dfsr_viz STATIC ${DFSR_VIZ_SOURCES})
target_include_directories(dfsr_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(dfsr_viz PUBLIC dfsr_datasets PRIVATE PNG::PNG nlohmann_json::nlohmann_json)
dfsr_warnings(dfsr_viz)

# The viewer's own script, compiled in (viz/web/viewer.js).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.js DFSR_VIEWER_JS)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/viewer_js.hpp.in
     "// Generated from viz/web/viewer.js by viz/CMakeLists.txt.\n#pragma once\n"
     "namespace dfsr::viz {\ninline constexpr const char* kViewerJs = R\"dfsrjs(@DFSR_VIEWER_JS@)dfsrjs\";\n}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/viewer_js.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_js.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.js)

# three.js from the npm registry, pinned, installed once into the build tree. 0.147.0 is the
# last release with both a classic build (build/three.min.js) and classic OrbitControls
# (examples/js), which an inlined file:// page can load without ES-module imports.
set(DFSR_THREE_VERSION 0.147.0)
set(DFSR_NPM_DIR ${CMAKE_BINARY_DIR}/npm)
set(DFSR_THREE_JS ${DFSR_NPM_DIR}/node_modules/three/build/three.min.js)
set(DFSR_ORBIT_JS ${DFSR_NPM_DIR}/node_modules/three/examples/js/controls/OrbitControls.js)
find_program(DFSR_NPM npm)
if(DFSR_NPM)
  add_custom_command(
    OUTPUT ${DFSR_THREE_JS} ${DFSR_ORBIT_JS}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${DFSR_NPM_DIR}
    COMMAND ${DFSR_NPM} install --prefix ${DFSR_NPM_DIR} --no-save --no-audit --no-fund
            --loglevel=error three@${DFSR_THREE_VERSION}
    COMMENT "npm install three@${DFSR_THREE_VERSION} (the HTML viewer)"
    VERBATIM)
  add_custom_target(dfsr_threejs ALL DEPENDS ${DFSR_THREE_JS} ${DFSR_ORBIT_JS})
else()
  message(WARNING "npm not found: `dfsr render --out X.html` will refuse to write the viewer "
                  "(install npm, scripts/packages.txt)")
  add_custom_target(dfsr_threejs)
endif()
target_compile_definitions(dfsr_viz PRIVATE DFSR_THREE_JS="${DFSR_THREE_JS}"
                                            DFSR_ORBIT_CONTROLS_JS="${DFSR_ORBIT_JS}")
