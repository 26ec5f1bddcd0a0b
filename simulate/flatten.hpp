// CLUTCHOPT_FLATTEN: every call inside the function inlined (GCC's and Clang's `flatten`).
// Why: the closed loop's right-hand side and outputs are a few hundred small scalar
// operations; on ceres::Jet<double, 8> each is an Eigen expression of its own that GCC 12
// at -O3 leaves out of line (a call per operation). Flattened, one Jet<8> right-hand side
// takes 0.4 µs instead of 1.5 µs and a double one 92 ns instead of 108 ns (bench_simulate
// BM_RightHandSide), with the same results: inlining changes no operation.
// Only in optimised builds without AddressSanitizer: in the sanitised test build it
// lengthens the compiles of the Jet instantiations for no use.
#pragma once

#if defined(__GNUC__) && defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
#define CLUTCHOPT_FLATTEN [[gnu::flatten]]
#else
#define CLUTCHOPT_FLATTEN
#endif
