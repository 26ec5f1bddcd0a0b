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
clutchopt_add_benchmark(bench_simulate clutchopt::simulate Ceres::ceres)
clutchopt_add_benchmark(bench_fit clutchopt::fit)
clutchopt_add_benchmark(bench_engine clutchopt::studies)
