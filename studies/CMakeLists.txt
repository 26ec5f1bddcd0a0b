# clutchopt::studies — study files, parameter files, output writing — and the `clutchopt` CLI.
# The only module that touches the file system and the command line.
add_library(clutchopt_studies STATIC
  engine/case_engine.cpp
  engine/case_store.cpp
  engine/cluster.cpp
  engine/progress.cpp
  engine/study_database.cpp
  input_files.cpp
  output_directory.cpp
  output_lock.cpp
  stop_request.cpp
  fit_section.cpp
  parameter_file.cpp
  simulation_section.cpp
  co_design_section.cpp
  optimize_common.cpp
  optimize_section.cpp
  study_runner.cpp
  surface.cpp
  surface_output.cpp
  surface_section.cpp
  doe_sampling.cpp doe_section.cpp
  report_section.cpp
  quasi_static_section.cpp
  upshift_section.cpp)
add_library(clutchopt::studies ALIAS clutchopt_studies)
set_target_properties(clutchopt_studies PROPERTIES EXPORT_NAME studies)
target_include_directories(clutchopt_studies PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
target_link_libraries(clutchopt_studies PUBLIC clutchopt::model clutchopt::fit tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
clutchopt_set_options(clutchopt_studies)
# CLUTCHOPT_UNITY_BUILD (CMakeLists.txt): the library's files compiled 8 at a time as one
# translation unit. Most files parse toml++ or nlohmann/json (the ones that read or write
# study files: 38 and 46 of the project's 150 files), Eigen and the model, and generate their inline code
# again; a batch does that once. A file's helpers in its anonymous
# namespace therefore take names no other file of the library uses.
set_target_properties(clutchopt_studies PROPERTIES UNITY_BUILD ${CLUTCHOPT_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
target_link_libraries(clutchopt_studies PUBLIC clutchopt::simulate)
target_link_libraries(clutchopt_studies PUBLIC clutchopt::optimize)
target_link_libraries(clutchopt_studies PRIVATE SQLite::SQLite3 Threads::Threads)
if(CLUTCHOPT_HAVE_MPI)
  target_link_libraries(clutchopt_studies PRIVATE MPI::MPI_CXX)
  set_property(SOURCE engine/cluster.cpp APPEND PROPERTY COMPILE_DEFINITIONS CLUTCHOPT_HAVE_MPI)
endif()

# The CLI's objects, shared by `clutchopt` and the tests' executable with an extra section kind.
add_library(clutchopt_cli OBJECT
  main.cpp
  command_params.cpp
  command_quasi_static.cpp
  command_fit.cpp
  command_run.cpp
  command_simulate.cpp
  command_optimize.cpp
  command_surface.cpp
  command_upshift.cpp)
target_link_libraries(clutchopt_cli PUBLIC clutchopt::studies CLI11::CLI11)
clutchopt_set_options(clutchopt_cli)
set_target_properties(clutchopt_cli PROPERTIES UNITY_BUILD ${CLUTCHOPT_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)  # as the library

add_executable(clutchopt)
target_link_libraries(clutchopt PRIVATE clutchopt_cli)
clutchopt_set_options(clutchopt)

install(TARGETS clutchopt_studies EXPORT clutchoptTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS clutchopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clutchopt/studies
        FILES_MATCHING PATTERN "*.hpp")
# [[optimum_surface]]: surfaces of optima (issue 11).
target_sources(clutchopt_studies PRIVATE optimum_surface_section.cpp optimum_surface_output.cpp)

# [[pareto]]: Pareto fronts by epsilon-constraint and NSGA-II on the engine.
target_sources(clutchopt_studies PRIVATE pareto_section.cpp)
target_sources(clutchopt_studies PRIVATE parameter_target.cpp uncertain_inputs.cpp case_outputs.cpp design_point.cpp montecarlo_statistics.cpp montecarlo_section.cpp
  sobol_indices.cpp local_sensitivity.cpp sensitivity_section.cpp)
target_sources(clutchopt_studies PRIVATE robust_section.cpp)
