# Catch2 tests, one file per source file; each registered with ctest via catch_discover_tests.
include(Catch)
add_library(clutchopt_test_main STATIC test_main.cpp)
target_link_libraries(clutchopt_test_main PUBLIC Catch2::Catch2)

function(clutchopt_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE clutchopt_test_main ${ARGN})
  target_compile_definitions(${name} PRIVATE CLUTCHOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  clutchopt_set_options(${name})
  catch_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES TIMEOUT 600)
endfunction()

clutchopt_add_test(model_quasi_static_test clutchopt::model Ceres::ceres)
