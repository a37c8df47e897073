// Fixed-length kernels for the SUNDIALS serial vectors that hold the plant state.
//
// The integrators restart at every 1 ms tick, and with a cheap right-hand side SUNDIALS'
// generic serial vector loops (runtime length, no vectorisation across the few operands a
// Runge-Kutta stage combines) were a fifth of the default integrator's time. The state has
// a compile-time length, so the hot operations are replaced by loops of that length; the
// results are the same sums in the same order.
#pragma once

#include <sundials/sundials_nvector.h>

namespace kurmet::plant {

/// Installs the fixed-length kernels into v's operation table (clones inherit them).
/// v must be a serial vector of length kNumStates.
void UseFixedSizeVectorOps(N_Vector v);

}  // namespace kurmet::plant
