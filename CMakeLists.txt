cmake_minimum_required(VERSION 3.25)
project(erd VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the data-set reader and the evaluation are benchmarked, and a Debug
# build is asked for explicitly (BUILD_TYPE=Debug scripts/build.sh).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ERD_WERROR "Turn warnings into errors" OFF)
option(ERD_BUILD_TESTS "Build the tests" ON)
option(ERD_BUILD_BENCH "Build the benchmarks" ON)
option(ERD_FUZZ "Build the libFuzzer targets (clang; with ASan and UBSan)" OFF)
# Data-parallel training and evaluation over MPI (core/dist.h) when Open MPI is installed
# (Debian: libopenmpi-dev openmpi-bin); without it erd runs as one process.
option(ERD_WITH_MPI "Build with MPI if it is found" ON)
# The Python module `erd` (python/, docs/python.md), built with pybind11 (Debian: pybind11-dev
# python3-pybind11) for Debian's interpreter with numpy (python3-numpy, python3-dev). AUTO
# builds it when those are found, ON fails the configure when they are not, OFF leaves it out.
# Not an option(): a cached OFF from a configure before the packages were installed would
# keep it off for good.
set(ERD_WITH_PYTHON AUTO CACHE STRING "Build the Python module erd: AUTO, ON or OFF")
set_property(CACHE ERD_WITH_PYTHON PROPERTY STRINGS AUTO ON OFF)

# ccache when installed (scripts/setup.sh installs it): CI builds a fresh clone three times
# (Release, ASan + UBSan, TSan); with paths taken relative to the source tree and the working
# directory left out of the hash, a clone at another path reuses the objects of the last one.
find_program(ERD_CCACHE ccache)
if(ERD_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
                                  CCACHE_NOHASHDIR=1 ${ERD_CCACHE})
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
# GCC 12 at -O3 reports -Wrestrict on plain std::string concatenation inside libstdc++
# (GCC bug 105329, fixed in GCC 13): a false positive, so it is not allowed to fail the build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(ERD_WERROR)
  add_compile_options(-Werror)
endif()
# -march=native is left out on purpose: results must not depend on the machine that built
# them. -O3 gives the auto-vectoriser the parser and distance loops.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

if(ERD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ERD_FUZZ needs clang (CXX=clang++-14)")
  endif()
  # Coverage instrumentation for the fuzzers in every object; tests link without libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(CLI11 REQUIRED)
# oneDNN (libdnnl-dev) for the float convolutions of the video networks (nn/conv_dnnl.h) and
# the float matrix products (nn/gemm.h).
find_package(dnnl CONFIG REQUIRED)
# OpenCV's video module for the optical-flow baseline: Debian's -dev packages ship no CMake or
# pkg-config file for it, so the header directory and the three libraries are found directly.
find_path(OPENCV_INCLUDE_DIR opencv2/video/tracking.hpp PATHS /usr/include/opencv4 REQUIRED)
foreach(lib opencv_video opencv_imgproc opencv_core)
  find_library(${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND OPENCV_LIBRARIES ${${lib}_LIBRARY})
endforeach()
if(ERD_WITH_MPI AND NOT ERD_FUZZ)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "erd: building with MPI (${MPI_CXX_LIBRARIES})")
else()
  message(STATUS "erd: building without MPI")
endif()

set(ERD_PYTHON OFF)
if(NOT ERD_WITH_PYTHON STREQUAL "OFF" AND NOT ERD_FUZZ)
  # Debian's interpreter rather than a pyenv or virtualenv python3 earlier on PATH: the
  # python3-numpy and python3-pybind11 the module is built and tested against are its.
  # -DPython3_EXECUTABLE=... picks another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy QUIET)
  # Only with Python3 found: otherwise pybind11's config runs its own search for Python, which
  # fails the configure instead of reporting that the module cannot be built.
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(ERD_PYTHON ON)
  elseif(ERD_WITH_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "ERD_WITH_PYTHON=ON needs python3-dev, python3-numpy, pybind11-dev and "
                        "python3-pybind11 (scripts/setup.sh installs them)")
  endif()
endif()
if(ERD_PYTHON)
  message(STATUS "erd: building the Python module (${Python3_EXECUTABLE} ${Python3_VERSION}, "
                 "numpy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")
  # The static module libraries go into the module's shared object, so they need
  # position-independent code; the tests and benchmarks, defined later, keep the default.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
elseif(ERD_WITH_PYTHON STREQUAL "OFF" OR ERD_FUZZ)
  message(STATUS "erd: building without the Python module (ERD_WITH_PYTHON=OFF, or ERD_FUZZ)")
else()
  message(STATUS "erd: building without the Python module: python3-dev, python3-numpy, "
                 "pybind11-dev or python3-pybind11 not found for ${Python3_EXECUTABLE}")
endif()

add_subdirectory(src/erd)
if(ERD_PYTHON)
  # The importable package in the build tree: PYTHONPATH=build/python python3 -c "import erd".
  set(ERD_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
  add_subdirectory(python)
  unset(CMAKE_POSITION_INDEPENDENT_CODE)
endif()

if(ERD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ERD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ERD_FUZZ)
  add_subdirectory(fuzz)
endif()
