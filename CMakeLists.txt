cmake_minimum_required(VERSION 3.22)
project(dfsr VERSION 0.1.0 LANGUAGES CXX)

# Release by default: dfsr is a benchmark framework, and debug timings mean nothing.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(DFSR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DFSR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DFSR_BUILD_BENCH "Build Google Benchmark micro-benchmarks" ON)

include(cmake/DfsrWarnings.cmake)

if(DFSR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(CGAL REQUIRED)
find_package(octomap REQUIRED)
# Point cloud and mesh files (PCD, PLY, OBJ, STL): datasets/src/open3d_reader.cpp only.
find_package(Open3D REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(embree 3 REQUIRED)
# Header-only: Boost.Geometry's R-tree (variants/src/stabbing/rtree_stabbing.cpp).
find_package(Boost 1.74 REQUIRED)
if(DFSR_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(DFSR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Build facts recorded in every result file.
string(TOUPPER "${CMAKE_BUILD_TYPE}" DFSR_BUILD_TYPE_UPPER)
set(DFSR_BUILD_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${DFSR_BUILD_TYPE_UPPER}}")
string(STRIP "${DFSR_BUILD_FLAGS}" DFSR_BUILD_FLAGS)
if(DFSR_SANITIZE)
  string(APPEND DFSR_BUILD_FLAGS " -fsanitize=address,undefined")
endif()

add_subdirectory(kernel)
add_subdirectory(variants)
add_subdirectory(datasets)
add_subdirectory(reports)
add_subdirectory(planning)
add_subdirectory(bench)
add_subdirectory(apps)
if(DFSR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
