cmake_minimum_required(VERSION 3.25)
project(seepsph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(SEEP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(SEEP_RESULTS_DIR ${CMAKE_BINARY_DIR}/results CACHE PATH "Where cases append metric records")

# Python parts run on Debian's interpreter, which has pandas/matplotlib/numpy/h5py.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with Debian's scientific packages")
find_package(Python3 REQUIRED COMPONENTS Interpreter)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)
find_package(HYPRE 2.20 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

include(GitCommit)

add_library(seep_warnings INTERFACE)
target_compile_options(seep_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${SEEP_WARNINGS_AS_ERRORS}>:-Werror>)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string operator+ at -O2
# (GCC bug 105329); they are not in our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(seep_warnings INTERFACE -Wno-restrict)
endif()

enable_testing()
add_subdirectory(solver)
add_subdirectory(verification)
add_subdirectory(benchmarks)
add_subdirectory(reports)
add_subdirectory(validation)
