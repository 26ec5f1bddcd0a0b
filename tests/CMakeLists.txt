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

clutchopt_add_test(model_actuator_params_test clutchopt::model)
clutchopt_add_test(model_aiding_force_test clutchopt::model Ceres::ceres)
clutchopt_add_test(model_ball_screw_test clutchopt::model)
clutchopt_add_test(model_diaphragm_test clutchopt::model Ceres::ceres)
clutchopt_add_test(model_lever_test clutchopt::model)
clutchopt_add_test(model_quasi_static_test clutchopt::model Ceres::ceres)
clutchopt_add_test(model_spring_test clutchopt::model Ceres::ceres)
clutchopt_add_test(studies_parameter_file_test clutchopt::studies)
clutchopt_add_test(studies_surface_test clutchopt::studies)
clutchopt_add_test(studies_cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(studies_cli_test PRIVATE CLUTCHOPT_EXECUTABLE="$<TARGET_FILE:clutchopt>")
add_dependencies(studies_cli_test clutchopt)

# The libraries install as a CMake package usable by another project.
add_test(NAME install_and_use_cmake_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.cmake)
set_tests_properties(install_and_use_cmake_package PROPERTIES TIMEOUT 300)
clutchopt_add_test(optimize_solver_test clutchopt::optimize)
clutchopt_add_test(optimize_quasi_static_design_test clutchopt::studies)
clutchopt_add_test(model_dynamics_test clutchopt::model Ceres::ceres)
clutchopt_add_test(simulate_closed_loop_test clutchopt::simulate Ceres::ceres)
clutchopt_add_test(driveline_model_test clutchopt::model Ceres::ceres)
clutchopt_add_test(driveline_upshift_test clutchopt::model Ceres::ceres)
clutchopt_add_test(driveline_upshift_section_test clutchopt::studies)
