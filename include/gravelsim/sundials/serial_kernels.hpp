#pragma once
// Compiled replacements for the serial N_Vector kernels that IDA calls on
// every step. The serial kernels of the SUNDIALS build gravelsim links
// (Debian's 6.4.1) are compiled without optimisation: every loop index and
// pointer goes through the stack, and these loops were over half of the run
// time of a 10^4-mass chain. Each replacement computes every entry with the
// same floating-point operations in the same order as the SUNDIALS kernel
// it replaces (including its special cases, such as a*(x+y) for a == b), so
// results are bit for bit the same; the one exception is the weighted
// square sum of a single vector, summed in four partial sums.
#include <nvector/nvector_serial.h>

namespace gravelsim::sundials {

// Installs the replacements into v's operation table (clones of v copy it).
void install_serial_kernels(N_Vector v);

// Makes v's (and its clones') "weighted RMS norm" the weighted max norm, so
// IDA's error and Newton tests ask every unknown to meet its own tolerance
// instead of the network's average: the nonlinear transient's choice
// (docs/transient.md, "Error norm").
void use_max_error_norm(N_Vector v);

}  // namespace gravelsim::sundials
