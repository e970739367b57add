cmake_minimum_required(VERSION 3.25)
project(auvplan VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Time-optimal path planning for AUVs in time-varying, depth-dependent currents")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AUVPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AUVPLAN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(AUVPLAN_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(AUVPLAN_WITH_MPI "Build the MPI executor (Open MPI)" ON)
option(AUVPLAN_BUILD_PYTHON "Build the Python package (pybind11; python/)" ON)
option(AUVPLAN_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (clang; the fuzz preset)" OFF)
set(AUVPLAN_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address;undefined' or 'thread'")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_library(auvplan_warnings INTERFACE)
target_compile_options(auvplan_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports false -Wrestrict positives inside std::string concatenation
  # at -O3 (GCC bug 105329).
  target_compile_options(auvplan_warnings INTERFACE -Wno-restrict)
endif()
if(AUVPLAN_WARNINGS_AS_ERRORS)
  target_compile_options(auvplan_warnings INTERFACE -Werror)
endif()

if(AUVPLAN_SANITIZE)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC's -Wmaybe-uninitialized is unreliable with sanitizer instrumentation
    # (its manual says so); it fires inside <regex> and <functional> here.
    target_compile_options(auvplan_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
  list(JOIN AUVPLAN_SANITIZE "," _auvplan_san)
  add_compile_options(-fsanitize=${_auvplan_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_auvplan_san})
endif()

if(AUVPLAN_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AUVPLAN_BUILD_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  # Everything is instrumented for coverage and checked by ASan and UBSan; only
  # the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(pugixml REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
find_package(netCDF REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
if(AUVPLAN_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

include(GNUInstallDirs)
if(AUVPLAN_BUILD_PYTHON AND NOT AUVPLAN_BUILD_FUZZ)
  # Debian's interpreter, whose packages (numpy, xarray, pytest) the module is
  # tested with, over one earlier on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
endif()
add_subdirectory(src)
if(AUVPLAN_BUILD_FUZZ)
  add_subdirectory(fuzz)
else()
  add_subdirectory(apps)
  include(cmake/install.cmake)
endif()

if(AUVPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AUVPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AUVPLAN_BUILD_PYTHON AND NOT AUVPLAN_BUILD_FUZZ)
  add_subdirectory(python)  # after enable_testing: its pytest run is a ctest test
endif()
