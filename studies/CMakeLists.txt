# clutchopt::studies — study files, parameter files, output writing — and the `clutchopt` CLI.
# The only module that touches the file system and the command line. Its folders, in the
# order they may include each other (docs/architecture.md; tests/repository/layering_test.cpp):
#   cli/      the command line: main and one command_*.cpp per subcommand
#   (root)    the study runner: reads a study file, checks and runs its sections; the kinds' table
#   kinds/    one file pair per section kind ([[doe]], [[optimize]], ...), the kinds' table types
#             and code several kinds share (the optimize problems' specs)
#   io/       TOML and field readers, parameter files, summaries, output folders, plots, JSON, text
#   engine/   the case engine: case database (SQLite), threads, MPI ranks, progress
add_library(clutchopt_studies STATIC
  study_runner.cpp
  section_kinds.cpp
  section_key_docs.cpp
  engine/case_engine.cpp
  engine/case_store.cpp
  engine/cluster.cpp
  engine/local_evaluation.cpp
  engine/progress.cpp
  engine/study_database.cpp
  io/case_outputs_reader.cpp
  io/design_point.cpp
  io/diaphragm_fit.cpp
  io/input_files.cpp
  io/output_directory.cpp
  io/output_lock.cpp
  io/output_marker.cpp
  io/parameter_file.cpp
  io/section_diaphragm.cpp
  io/status_lines.cpp
  io/stop_request.cpp
  io/emergency_cleanup.cpp
  io/surface_output.cpp
  io/uncertain_inputs_reader.cpp
  kinds/doe_section.cpp
  kinds/fit_section.cpp
  kinds/montecarlo_section.cpp
  kinds/optimize_co_design.cpp
  kinds/optimize_common.cpp
  kinds/optimize_section.cpp
  kinds/optimize_sizing.cpp
  kinds/optimize_spec.cpp
  kinds/optimum_surface_output.cpp
  kinds/optimum_surface_section.cpp
  kinds/pareto_section.cpp
  kinds/quasi_static_section.cpp
  kinds/report_section.cpp
  kinds/robust_section.cpp
  kinds/section_kind.cpp
  kinds/sensitivity_section.cpp
  kinds/simulation_section.cpp
  kinds/surface_section.cpp
  kinds/upshift_section.cpp)
add_library(clutchopt::studies ALIAS clutchopt_studies)
set_target_properties(clutchopt_studies PROPERTIES EXPORT_NAME studies)
target_include_directories(clutchopt_studies PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
target_link_libraries(clutchopt_studies PUBLIC clutchopt::model clutchopt::fit clutchopt::uq clutchopt::simulate
                      clutchopt::optimize clutchopt::analysis tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
clutchopt_set_options(clutchopt_studies)
# CLUTCHOPT_UNITY_BUILD (CMakeLists.txt): the library's files compiled 8 at a time as one
# translation unit. Most files parse toml++ or nlohmann/json (the ones that read or write
# study files: 38 and 46 of the project's 150 files), Eigen and the model, and generate their inline code
# again; a batch does that once. A file's helpers in its anonymous
# namespace therefore take names no other file of the library uses.
set_target_properties(clutchopt_studies PROPERTIES UNITY_BUILD ${CLUTCHOPT_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
target_link_libraries(clutchopt_studies PRIVATE SQLite::SQLite3 Threads::Threads TBB::tbb)
if(CLUTCHOPT_HAVE_MPI)
  target_link_libraries(clutchopt_studies PRIVATE MPI::MPI_CXX)
  set_property(SOURCE engine/cluster.cpp APPEND PROPERTY COMPILE_DEFINITIONS CLUTCHOPT_HAVE_MPI)
endif()

# The CLI's objects, shared by `clutchopt` and the tests' executable with an extra section kind.
add_library(clutchopt_cli OBJECT
  cli/main.cpp
  cli/command_params.cpp
  cli/command_quasi_static.cpp
  cli/command_fit.cpp
  cli/command_run.cpp
  cli/command_simulate.cpp
  cli/command_optimize.cpp
  cli/command_surface.cpp
  cli/command_upshift.cpp
  cli/command_page.cpp
  cli/command_section_keys.cpp)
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

# The report page of every study output folder (studies/io/report_page.hpp, issue 29).
include(io/report_page.cmake)
