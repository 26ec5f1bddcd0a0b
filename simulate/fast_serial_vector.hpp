// Compiled vector operations for SUNDIALS' serial N_Vector, installed into a vector's
// operation table (every clone CVODES makes copies the table, N_VCopyOps). Each op
// computes exactly what NVECTOR_SERIAL computes, element by element in the same order and
// with the same special cases of N_VLinearSum (a = b: a (x + y); a = −b: a (x − y)), so a
// simulation gives bit for bit the same numbers; only faster.
// Why hand-written: the Debian SUNDIALS 6.4 libraries are built without optimisation (the
// serial kernels spill every value to the stack: ~23 instructions per element of
// z = a x + b y), and with 6-15 states CVODE's time goes mostly into these kernels
// (callgrind: N_VLinearSum alone ~40 % of a simulation). The fused and vector-array
// operations run the loops of SUNDIALS' generic fallbacks (used while the serial vector's
// fused ops are off, its default) over these ops, in the same order, so their results are
// unchanged too.
#pragma once

#include <nvector/nvector_serial.h>

namespace clutchopt {

/// Replaces the element-wise operations of a serial vector by compiled ones (identical
/// results). Returns v.
N_Vector UseCompiledSerialOperations(N_Vector v);

}  // namespace clutchopt
