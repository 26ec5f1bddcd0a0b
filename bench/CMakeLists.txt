# Google Benchmark executables; not run by ctest. Each reports medians with
# --benchmark_repetitions=N --benchmark_report_aggregates_only=true.
function(clutchopt_add_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARGN})
  clutchopt_set_options(${name})
endfunction()

clutchopt_add_benchmark(bench_quasi_static clutchopt::model Ceres::ceres)
clutchopt_add_benchmark(bench_optimize clutchopt::studies)
target_compile_definitions(bench_optimize PRIVATE CLUTCHOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
clutchopt_add_benchmark(bench_driveline clutchopt::model Ceres::ceres)
# bench_simulate also runs a minimal program on CVODES directly (the side-by-side baseline).
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense)
clutchopt_add_benchmark(bench_simulate clutchopt::simulate Ceres::ceres SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
                        SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
# bench_dense_lu: the Newton matrices' LU against Eigen's fixed-size one and SUNDIALS' dense solver.
clutchopt_add_benchmark(bench_dense_lu clutchopt::simulate Eigen3::Eigen SUNDIALS::nvecserial_shared
                        SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
clutchopt_add_benchmark(bench_fit clutchopt::fit clutchopt_reference_fit)
clutchopt_add_benchmark(bench_engine clutchopt::studies)
target_compile_definitions(bench_engine PRIVATE CLUTCHOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
clutchopt_add_benchmark(bench_pareto clutchopt::studies)
target_compile_definitions(bench_pareto PRIVATE CLUTCHOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
clutchopt_add_benchmark(bench_montecarlo clutchopt::studies)
target_compile_definitions(bench_montecarlo PRIVATE CLUTCHOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_closed_loop_case: a closed-loop [[doe]] case of studies/doe_sizing.toml against its simulation.
clutchopt_add_benchmark(bench_closed_loop_case clutchopt::studies)
target_compile_definitions(bench_closed_loop_case PRIVATE CLUTCHOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# cvode_steps_by_tolerance: a plain program (a table of CVODE's step counts against the work
# estimate over the tolerances, docs/reliability.md#bounded-work), not a Google Benchmark.
add_executable(cvode_steps_by_tolerance cvode_steps_by_tolerance.cpp)
target_link_libraries(cvode_steps_by_tolerance PRIVATE clutchopt::studies)
target_compile_definitions(cvode_steps_by_tolerance PRIVATE CLUTCHOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
clutchopt_set_options(cvode_steps_by_tolerance)
