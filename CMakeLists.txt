cmake_minimum_required(VERSION 3.20)
project(densus VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DENSUS_WERROR "Treat warnings as errors" ON)
option(DENSUS_ENGINE "Build the DEM engine (off: analysis only)" ON)
option(DENSUS_ANALYSIS "Build the analysis library and densus-analyze" ON)
option(DENSUS_PYTHON "Build the pybind11 module" ON)
option(DENSUS_TESTS "Build the tests" ON)
option(DENSUS_BENCH "Build the benchmarks" ON)

# Warnings on and clean for our own targets (applied through densus_warnings).
add_library(densus_warnings INTERFACE)
target_compile_options(densus_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion
  -Wno-sign-conversion $<$<BOOL:${DENSUS_WERROR}>:-Werror>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED)

# Code version stored in every run file: written at every build by cmake/write_version.cmake
# (engine/CMakeLists.txt), so that it is the commit that was built.

add_subdirectory(common)
if(DENSUS_ENGINE)
  add_subdirectory(engine)
else()
  set(DENSUS_PYTHON OFF)
endif()
if(DENSUS_ANALYSIS AND EXISTS ${CMAKE_SOURCE_DIR}/analysis/CMakeLists.txt)
  add_subdirectory(analysis)
endif()
if(DENSUS_PYTHON)
  add_subdirectory(python)
endif()
if(DENSUS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DENSUS_BENCH)
  add_subdirectory(bench)
endif()
