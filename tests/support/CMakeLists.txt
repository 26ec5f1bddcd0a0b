# Reference implementations kept outside the libraries: what a test checks the library
# against and a benchmark measures beside it, in one run.
#  - clutchopt_reference_fit: FitCurve as it was before the fast path (reference_fit.cpp),
#    for tests/fit/fit_fast_path_test.cpp and bench/bench_fit.cpp.
#  - quasi_static_through_angle.hpp (header only): the quasi-static model's former θ form,
#    for tests/model/property_test.cpp and bench/bench_quasi_static.cpp.
add_library(clutchopt_reference_fit STATIC reference_fit.cpp)
target_link_libraries(clutchopt_reference_fit PUBLIC clutchopt::fit)
clutchopt_set_options(clutchopt_reference_fit)
