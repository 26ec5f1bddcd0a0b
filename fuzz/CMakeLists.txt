# libFuzzer targets for clutchopt's input readers. A project of its own, built with clang
# by scripts/fuzz.sh (build-fuzz/):
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
# Every source is compiled with -fsanitize=fuzzer-no-link,address,undefined (coverage for
# libFuzzer, ASan, UBSan that aborts); the targets link -fsanitize=fuzzer.
#   fuzz_csv_reader       fit/force_travel_data.cpp only (cheap: CI builds this one)
#   fuzz_parameter_file   ReadParameterFile (studies/io/parameter_file.cpp), linked with
#                         clutchopt::studies: the reader calls the decimal parser, the
#                         input-file checks, the TOML reader and the fit summaries, which
#                         call the output folder's marker and lock code in turn
#   fuzz_study_check      clutchopt::studies (CheckStudy): the study reader knows every
#                         section kind, so this one compiles all of clutchopt
cmake_minimum_required(VERSION 3.25)
project(clutchopt_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1")
set(CLUTCHOPT_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# See the top-level CMakeLists.txt: under ASan Eigen must keep the plain malloc, as libceres does.
add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
add_compile_options(-fsanitize=fuzzer-no-link ${FUZZ_SANITIZERS})
add_link_options(${FUZZ_SANITIZERS})

option(CLUTCHOPT_FUZZ_CSV_ONLY "Only the CSV reader target (does not configure the clutchopt libraries)" OFF)

function(clutchopt_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CLUTCHOPT_SOURCE})
  target_compile_definitions(${name} PRIVATE CLUTCHOPT_SOURCE_DIR="${CLUTCHOPT_SOURCE}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

clutchopt_add_fuzzer(fuzz_csv_reader csv_reader_fuzzer.cpp ${CLUTCHOPT_SOURCE}/fit/force_travel_data.cpp)

if(NOT CLUTCHOPT_FUZZ_CSV_ONLY)
  set(CLUTCHOPT_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(CLUTCHOPT_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
  set(CLUTCHOPT_SANITIZE OFF CACHE BOOL "" FORCE)  # the flags above already sanitize everything
  add_subdirectory(${CLUTCHOPT_SOURCE} clutchopt EXCLUDE_FROM_ALL)
  clutchopt_add_fuzzer(fuzz_parameter_file parameter_file_fuzzer.cpp)
  target_link_libraries(fuzz_parameter_file PRIVATE clutchopt::studies)
  clutchopt_add_fuzzer(fuzz_study_check study_check_fuzzer.cpp)
  target_link_libraries(fuzz_study_check PRIVATE clutchopt::studies)
endif()
