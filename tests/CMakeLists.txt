# Catch2 tests. tests/ mirrors the source tree: the tests of model/lever.hpp are in
# tests/model/lever_test.cpp, those of studies/io/text.hpp in tests/studies/io/text_test.cpp
# (a module with several aspects has MODULE_ASPECT_test.cpp), and each folder compiles into
# one executable named after it (model_tests, fit_tests, ..., studies_io_tests), plus the
# few that need their own process setup. tests/support/ holds what several test files share,
# tests/repository/ the checks of the repository itself (include rules, test names, links).
# Each Catch test case is registered with ctest by catch_discover_tests, so ctest runs every
# test case in its own process and `ctest -R` selects by test name;
# `build-test/tests/fit_tests '[huber]'` runs one executable's cases by tag or name.
#
# Why module executables: most of a test file's compile time is code generation for the
# same inline functions and templates (Catch2, Eigen, the model's Jet instantiations), once
# per translation unit. With CLUTCHOPT_UNITY_BUILD (on in the presets) CMake compiles the
# files of an executable UNITY_BUILD_BATCH_SIZE at a time as one translation unit, which
# generates that shared code once per batch: four model test files took 9.3 s of CPU
# separately and 3.7 s as one unit (g++ 12, -O1, ASan + UBSan). A test file therefore keeps
# its helpers in an anonymous namespace under names no other file of its executable uses.
include(Catch)
add_library(clutchopt_test_main STATIC support/test_main.cpp)
target_link_libraries(clutchopt_test_main PUBLIC Catch2::Catch2)

# clutchopt_add_test_executable(NAME SOURCES file.cpp... LIBRARIES target...)
function(clutchopt_add_test_executable name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBRARIES")
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE clutchopt_test_main ${arg_LIBRARIES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # "tests/support/run_command.hpp" etc.
  target_compile_definitions(${name} PRIVATE CLUTCHOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${CLUTCHOPT_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
  clutchopt_set_options(${name})
  catch_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES TIMEOUT 600)
endfunction()

# The physics (model/): closed forms against composed equations, Jet gradients against
# central differences, the driveline.
clutchopt_add_test_executable(model_tests
  SOURCES
    model/actuator_dynamics_test.cpp
    model/actuator_params_test.cpp
    model/aiding_force_test.cpp
    model/ball_screw_test.cpp
    model/diaphragm_test.cpp
    model/driveline_test.cpp
    model/format_number_test.cpp
    model/lever_test.cpp
    model/parameter_lookup_test.cpp
    model/plain_text_test.cpp
    model/quasi_static_sweep_test.cpp
    model/quasi_static_test.cpp
    model/spring_test.cpp
    model/upshift_test.cpp
  LIBRARIES clutchopt::model Ceres::ceres)

# Physical laws over random designs (RapidCheck): every parameter drawn over its full
# allowed range from the VisitFields list, failing designs shrunk and printed with field
# names; counts and seed are set in the test (docs/testing.md, "Property-based tests").
clutchopt_add_test_executable(model_property_tests
  SOURCES model/property_test.cpp
  LIBRARIES clutchopt::model Ceres::ceres rapidcheck)

# The diaphragm fits (fit/).
clutchopt_add_test_executable(fit_tests
  SOURCES
    fit/fit_fast_path_test.cpp
    fit/fit_nonlinear_test.cpp
    fit/fit_polynomial_test.cpp
    fit/force_travel_data_cells_test.cpp
    fit/force_travel_data_test.cpp
    fit/gradient_check_test.cpp
    fit/levenberg_marquardt_test.cpp
    fit/polynomial_huber_test.cpp
    fit/row_block_qr_test.cpp
    fit/statistics_test.cpp
  LIBRARIES clutchopt::fit clutchopt_reference_fit Ceres::ceres)

# The uncertainty-quantification mathematics (uq/): designs of experiments, Sobol and Morris
# estimators, sample statistics, the uncertain-input sampler and its targets.
clutchopt_add_test_executable(uq_tests
  SOURCES
    uq/counter_random_test.cpp
    uq/doe_sampling_test.cpp
    uq/montecarlo_statistics_test.cpp
    uq/parameter_target_test.cpp
    uq/sobol_indices_test.cpp
    uq/uncertain_inputs_test.cpp
  LIBRARIES clutchopt::uq Ceres::ceres)

# The dynamics (simulate/): CVODE, CVODES sensitivities, RK4, the existing actuator.
clutchopt_add_test_executable(simulate_tests
  SOURCES
    simulate/adaptive_quadratures_test.cpp
    simulate/adaptive_record_states_test.cpp
    simulate/adjoint_test.cpp
    simulate/closed_loop_equilibrium_test.cpp
    simulate/closed_loop_test.cpp
    simulate/dense_lu_test.cpp
    simulate/existing_system_test.cpp
    simulate/fast_serial_vector_test.cpp
    simulate/sensitivity_test.cpp
  LIBRARIES clutchopt::simulate Ceres::ceres)

# The solvers and the Problems (optimize/): analytic optima, multipliers, fronts, gradients
# of the closed-loop Problems on CVODES sensitivities.
clutchopt_add_test_executable(optimize_tests
  SOURCES
    optimize/calibration_test.cpp
    optimize/closed_loop_multi_objective_test.cpp
    optimize/co_design_test.cpp
    optimize/design_sweeps_test.cpp
    optimize/epsilon_constraint_test.cpp
    optimize/gradient_check_test.cpp
    optimize/multi_objective_test.cpp
    optimize/nsga2_test.cpp
    optimize/pid_tuning_test.cpp
    optimize/problem_gradients_test.cpp
    optimize/quasi_static_design_test.cpp
    optimize/quasi_static_multi_objective_test.cpp
    optimize/robust_sizing_test.cpp
    optimize/solver_test.cpp
  LIBRARIES clutchopt::studies Ceres::ceres)

# What a case computes (analysis/): case outputs, local sensitivities, surfaces.
clutchopt_add_test_executable(analysis_tests
  SOURCES
    analysis/case_outputs_test.cpp
    analysis/local_sensitivity_test.cpp
    analysis/surface_test.cpp
    analysis/written_name_test.cpp
  LIBRARIES clutchopt::analysis Ceres::ceres)

# The repository itself: the include rules of the layers (tests/repository/layering_rules.hpp,
# docs/architecture.md) read from every library file's #include lines, ctest-safe test
# names, and every relative link of the docs.
clutchopt_add_test_executable(repository_tests
  SOURCES
    repository/docs_links_test.cpp
    repository/layering_test.cpp
    repository/test_layout_test.cpp
    repository/test_names_test.cpp)

# The study engine's test section kind: clutchopt_with_test_kind is the `clutchopt` CLI plus
# the tests' [[engine_test]] kind.
add_library(clutchopt_engine_test_kind STATIC support/engine_test_kind.cpp)
target_link_libraries(clutchopt_engine_test_kind PUBLIC clutchopt::studies)
target_include_directories(clutchopt_engine_test_kind PRIVATE ${PROJECT_SOURCE_DIR})
clutchopt_set_options(clutchopt_engine_test_kind)
add_executable(clutchopt_with_test_kind support/engine_test_kind_registration.cpp)
target_link_libraries(clutchopt_with_test_kind PRIVATE clutchopt_cli clutchopt_engine_test_kind)
target_include_directories(clutchopt_with_test_kind PRIVATE ${PROJECT_SOURCE_DIR})
clutchopt_set_options(clutchopt_with_test_kind)

# clutchopt_add_study_test_executable(NAME SOURCES file.cpp... [LIBRARIES target...]): a
# test executable of studies/, in process and through the `clutchopt` executables.
function(clutchopt_add_study_test_executable name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBRARIES")
  clutchopt_add_test_executable(${name} SOURCES ${arg_SOURCES}
    LIBRARIES clutchopt::studies Ceres::ceres nlohmann_json::nlohmann_json SQLite::SQLite3 ${arg_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    CLUTCHOPT_EXECUTABLE="$<TARGET_FILE:clutchopt>"
    CLUTCHOPT_TEST_KIND_EXECUTABLE="$<TARGET_FILE:clutchopt_with_test_kind>")
  add_dependencies(${name} clutchopt clutchopt_with_test_kind)
endfunction()

# The study runner and what a whole run guarantees (studies/): data safety, signals, plots
# that fail, resume refusals, garbage input, the generated key tables of docs/sections.md.
clutchopt_add_study_test_executable(studies_tests
  SOURCES
    studies/bounded_work_test.cpp
    studies/debris_and_messages_test.cpp
    studies/garbage_input_test.cpp
    studies/indirect_inputs_test.cpp
    studies/later_section_refusals_test.cpp
    studies/named_diaphragm_test.cpp
    studies/no_feasible_design_test.cpp
    studies/operating_keys_test.cpp
    studies/plot_failures_test.cpp
    studies/refusals_leave_no_folders_test.cpp
    studies/reliability_test.cpp
    studies/resume_refusals_test.cpp
    studies/section_key_docs_test.cpp
    studies/signals_test.cpp
    studies/study_runner_test.cpp
    studies/valid_travel_reach_test.cpp)

# The commands (studies/cli/), through the executable.
clutchopt_add_study_test_executable(studies_cli_tests
  SOURCES
    studies/cli/command_fit_test.cpp
    studies/cli/commands_end_to_end_test.cpp
    studies/cli/commands_test.cpp)

# The readers and writers (studies/io/), one test file per module: parameter files, TOML
# fields and settings, summaries, text, CSV, output folders and locks, the report page.
clutchopt_add_study_test_executable(studies_io_tests
  SOURCES
    studies/io/case_outputs_reader_test.cpp
    studies/io/csv_table_test.cpp
    studies/io/decimal_number_test.cpp
    studies/io/design_point_test.cpp
    studies/io/diaphragm_fit_test.cpp
    studies/io/emergency_cleanup_test.cpp
    studies/io/gnuplot_script_test.cpp
    studies/io/input_error_test.cpp
    studies/io/input_files_test.cpp
    studies/io/invalid_result_error_test.cpp
    studies/io/json_fwd_test.cpp
    studies/io/json_test.cpp
    studies/io/key_table_test.cpp
    studies/io/output_directory_test.cpp
    studies/io/output_lock_test.cpp
    studies/io/output_marker_test.cpp
    studies/io/parameter_file_test.cpp
    studies/io/parameter_json_test.cpp
    studies/io/report_page_assets_test.cpp
    studies/io/report_page_test.cpp
    studies/io/results_index_test.cpp
    studies/io/section_diaphragm_test.cpp
    studies/io/section_fields_test.cpp
    studies/io/setting_fields_test.cpp
    studies/io/status_lines_test.cpp
    studies/io/stop_request_test.cpp
    studies/io/summary_file_test.cpp
    studies/io/surface_output_test.cpp
    studies/io/text_test.cpp
    studies/io/toml_fields_test.cpp
    studies/io/toml_file_test.cpp
    studies/io/uncertain_inputs_reader_test.cpp
    studies/io/version_test.cpp)
# version_test compares studies/io/version.hpp with the project version.
target_compile_definitions(studies_io_tests PRIVATE CLUTCHOPT_PROJECT_VERSION="${PROJECT_VERSION}")

# The section kinds (studies/kinds/), one test file per kind.
clutchopt_add_study_test_executable(studies_kinds_tests
  SOURCES
    studies/kinds/doe_section_test.cpp
    studies/kinds/fit_section_test.cpp
    studies/kinds/montecarlo_section_test.cpp
    studies/kinds/optimize_section_closed_loop_test.cpp
    studies/kinds/optimum_surface_section_test.cpp
    studies/kinds/pareto_section_dominance_test.cpp
    studies/kinds/pareto_section_test.cpp
    studies/kinds/quasi_static_section_test.cpp
    studies/kinds/report_section_test.cpp
    studies/kinds/robust_section_test.cpp
    studies/kinds/sensitivity_section_test.cpp
    studies/kinds/simulation_section_test.cpp
    studies/kinds/surface_section_test.cpp
    studies/kinds/upshift_section_test.cpp)

# The engine (studies/engine/): one test file per module (the case store, the study
# database, the threads, progress, the hash), in process with the test kind linked in (its
# registration must not reach the other study tests), and kill -9 / SIGTERM / --resume
# through the test-kind executable.
clutchopt_add_study_test_executable(studies_engine_tests
  SOURCES
    studies/engine/case_engine_cli_test.cpp
    studies/engine/case_engine_test.cpp
    studies/engine/case_checksum_test.cpp
    studies/engine/case_records_test.cpp
    studies/engine/case_section_test.cpp
    studies/engine/case_store_test.cpp
    studies/engine/fnv_hash_test.cpp
    studies/engine/local_evaluation_test.cpp
    studies/engine/progress_test.cpp
    studies/engine/record_stream_test.cpp
    studies/engine/study_database_test.cpp
  LIBRARIES clutchopt_engine_test_kind)

# COST: ctest -j starts the tests that take longest first (a clean clone has no timings
# yet), so that they overlap the many short ones instead of running alone at the end: the
# package build (a Release compile of a consumer), the clang build of the CSV fuzz smoke run
# and the MPI runs take 5-11 s each on a quiet machine and 50-210 s under load.

if(CLUTCHOPT_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  # OpenMPI keeps allocations to its exit that LeakSanitizer reports; suppressed for this test only
  # (the slow unwinder reaches the OpenMPI frames below its unloaded plugins).
  add_executable(studies_engine_mpi_test studies/engine/cluster_test.cpp)
  target_link_libraries(studies_engine_mpi_test PRIVATE clutchopt_test_main SQLite::SQLite3)
  target_include_directories(studies_engine_mpi_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(studies_engine_mpi_test PRIVATE
    CLUTCHOPT_TEST_KIND_EXECUTABLE="$<TARGET_FILE:clutchopt_with_test_kind>" CLUTCHOPT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(studies_engine_mpi_test clutchopt_with_test_kind)
  clutchopt_set_options(studies_engine_mpi_test)
  catch_discover_tests(studies_engine_mpi_test WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES TIMEOUT 600 COST 500 ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_openmpi.supp:fast_unwind_on_malloc=0")
endif()

# The libraries install as a CMake package usable by another project.
add_test(NAME install_and_use_cmake_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.cmake)
set_tests_properties(install_and_use_cmake_package PROPERTIES TIMEOUT 300 COST 1000)

# libFuzzer smoke run of the CSV reader, built with clang by scripts/fuzz.sh (two source
# files, ~30 s). The TOML targets cost minutes of clang CPU: replayed below instead.
find_program(CLUTCHOPT_CLANGXX clang++)
if(CLUTCHOPT_CLANGXX)
  add_test(NAME fuzz_csv_reader_smoke COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh 5000 fuzz_csv_reader)
  set_tests_properties(fuzz_csv_reader_smoke PROPERTIES TIMEOUT 600 COST 1000
                       ENVIRONMENT "CLUTCHOPT_FUZZ_BUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz;CLUTCHOPT_FUZZ_JOBS=1")
endif()
# Replay of the two TOML fuzz targets (their LLVMFuzzerTestOneInput linked into a g++ test
# against the libraries this build already has): corpus + shipped studies + seeded
# mutations. Not coverage-guided; the libFuzzer runs are scripts/fuzz.sh (docs/testing.md).
# One executable each: both targets define LLVMFuzzerTestOneInput.
clutchopt_add_test_executable(fuzz_parameter_file_replay_test
  SOURCES fuzz/parameter_file_replay_test.cpp ${PROJECT_SOURCE_DIR}/fuzz/parameter_file_fuzzer.cpp
  LIBRARIES clutchopt::studies)
clutchopt_add_test_executable(fuzz_study_check_replay_test
  SOURCES fuzz/study_check_replay_test.cpp ${PROJECT_SOURCE_DIR}/fuzz/study_check_fuzzer.cpp
  LIBRARIES clutchopt::studies)

# Every shipped study's report page in headless Chromium (tests/browser/): loads with no
# console error, draws one mark per embedded row, shows a pointed-at design's values.
add_test(NAME report_page_browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_pages_test.py
                 --clutchopt $<TARGET_FILE:clutchopt> --source ${PROJECT_SOURCE_DIR})
# Exit 77: Chromium, its driver or Selenium is not installed (scripts/install-dependencies.sh
# installs them); the test says which and is reported as skipped.
set_tests_properties(report_page_browser PROPERTIES TIMEOUT 600 COST 200 SKIP_RETURN_CODE 77
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
