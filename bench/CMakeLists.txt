# Google Benchmark executables; not run by ctest.
