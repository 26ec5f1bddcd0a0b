cmake_minimum_required(VERSION 3.25)
project(clutchopt VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Design optimisation of force-aided lever clutch actuators")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CLUTCHOPT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(CLUTCHOPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CLUTCHOPT_BUILD_TESTS "Build the Catch2 tests" ON)
option(CLUTCHOPT_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
# The test executables, the studies and optimize libraries and the CLI compile their files
# in batches of 8 as one translation unit (CMake's UNITY_BUILD; tests/CMakeLists.txt and
# studies/CMakeLists.txt say why). OFF compiles every file on its own (one-file rebuilds
# while editing; how a file that misses an include shows).
option(CLUTCHOPT_UNITY_BUILD "Compile the tests, studies, optimize and the CLI in unity batches" ON)
# Under ASan, Eigen stops trusting malloc's 16-byte alignment (__SANITIZE_ADDRESS__) and
# switches to its offset "handmade" allocator, which is ABI-incompatible with libceres (built
# without ASan): Eigen matrices freed across the boundary crash (bad-free in
# ceres::Covariance). ASan's malloc on x86-64 is 16-byte aligned, so keep Eigen's plain one.
if(CLUTCHOPT_SANITIZE)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
# The test build links ~70 executables against static Ceres and the sanitizer runtimes;
# GNU gold (part of Debian's binutils) links them in about 60 % of ld.bfd's CPU time.
set(CLUTCHOPT_LINKER "" CACHE STRING "Linker for -fuse-ld= (e.g. gold); empty: the compiler's default")
if(CLUTCHOPT_LINKER)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-fuse-ld=${CLUTCHOPT_LINKER}" CLUTCHOPT_LINKER_WORKS)
  if(CLUTCHOPT_LINKER_WORKS)
    add_link_options("-fuse-ld=${CLUTCHOPT_LINKER}")
  else()
    message(STATUS "clutchopt: -fuse-ld=${CLUTCHOPT_LINKER} does not link here; using the default linker")
  endif()
endif()

include(GNUInstallDirs)
include(cmake/ClutchoptTarget.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt>=3.11)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2 REQUIRED)
# uq/'s random numbers: Random123's Philox4x64 (header-only, Debian librandom123-dev, in the
# default include path; uq/counter_random.hpp).
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
# The study engine: the case database (SQLite 3), evaluation threads, and MPI ranks when an
# MPI is found (CLUTCHOPT_HAVE_MPI; `mpirun -np K clutchopt run STUDY.toml`).
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
# The engine's evaluation threads: oneTBB's task arena (studies/engine/local_evaluation.hpp).
find_package(TBB REQUIRED)
option(CLUTCHOPT_WITH_MPI "Build the study engine with MPI when an MPI is found" ON)
set(CLUTCHOPT_HAVE_MPI OFF)
if(CLUTCHOPT_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(CLUTCHOPT_HAVE_MPI ON)
  endif()
endif()
message(STATUS "clutchopt: study engine with MPI: ${CLUTCHOPT_HAVE_MPI}")

# The Python package (python/, issue 28): the pybind11 module `_clutchopt` around these
# libraries and the pure-Python package `clutchopt`. Debian's /usr/bin/python3 (numpy, scipy,
# pandas live there; the first python3 on PATH may be another interpreter without them) and
# pybind11-dev. ON by default when both are found. The libraries are then compiled as
# position-independent code, since the module is a shared object that links them (with
# -fno-semantic-interposition, cmake/ClutchoptTarget.cmake); docs/python.md says what that
# changes for the executables.
set(CLUTCHOPT_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the Python package")
if(NOT DEFINED Python_EXECUTABLE AND EXISTS "${CLUTCHOPT_PYTHON_EXECUTABLE}")
  set(Python_EXECUTABLE "${CLUTCHOPT_PYTHON_EXECUTABLE}")
endif()
find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module)
set(clutchopt_python_found OFF)
if(Python_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    set(clutchopt_python_found ON)
  endif()
endif()
option(CLUTCHOPT_BUILD_PYTHON "Build the Python package (pybind11 module and pure-Python package)" ${clutchopt_python_found})
if(CLUTCHOPT_BUILD_PYTHON)
  if(NOT clutchopt_python_found)
    message(FATAL_ERROR "CLUTCHOPT_BUILD_PYTHON needs the Python ${CLUTCHOPT_PYTHON_EXECUTABLE} development headers "
                        "(python3-dev) and pybind11 (pybind11-dev); or configure with -DCLUTCHOPT_BUILD_PYTHON=OFF")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
message(STATUS "clutchopt: Python package: ${CLUTCHOPT_BUILD_PYTHON} (${Python_EXECUTABLE})")

add_subdirectory(model)
add_subdirectory(fit)
add_subdirectory(uq)
add_subdirectory(simulate)
add_subdirectory(optimize)
add_subdirectory(analysis)
add_subdirectory(studies)

# Reference implementations that the tests check against and the benchmarks measure beside
# the library's (not part of any installed target).
if(CLUTCHOPT_BUILD_TESTS OR CLUTCHOPT_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)
endif()
if(CLUTCHOPT_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2.13 REQUIRED)
  # Property-based tests (tests/model/property_test.cpp): Debian's librapidcheck-dev.
  find_package(rapidcheck REQUIRED)
  add_subdirectory(tests)
endif()
if(CLUTCHOPT_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 REQUIRED)
  add_subdirectory(bench)
endif()
# After enable_testing(): python/ registers its pytest run with ctest.
if(CLUTCHOPT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# --- install as a CMake package: find_package(clutchopt) gives clutchopt::model, ... ---
include(CMakePackageConfigHelpers)
install(EXPORT clutchoptTargets NAMESPACE clutchopt::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clutchopt)
configure_package_config_file(cmake/clutchoptConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/clutchoptConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clutchopt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/clutchoptConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/clutchoptConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/clutchoptConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clutchopt)
