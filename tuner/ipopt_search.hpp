// The optimiser's interior-point backend, Ipopt (Debian coinor-libipopt-dev, with MUMPS):
// "ipopt", for smooth problems within box bounds and with the problem's constraints
// natively. Ipopt works on the parameters scaled to [0, 1] by their bounds; derivatives are
// forward differences of Problem::difference_step in those units (a backward one where the
// forward point fails), each set of n run as one batch on settings.workers threads (or the
// batch_evaluator hook). A least-squares problem (Problem::residual_count) gets the
// Gauss-Newton Hessian of its residuals' Jacobian (the constraints' curvature left out);
// another, Ipopt's limited-memory quasi-Newton one. A failed evaluation is an evaluation
// error to Ipopt, which then shortens its step. Internal to tuner/.
#pragma once

#include "tuner/optimiser.hpp"

namespace kurmet::tuner {

bool IsIpoptAlgorithm(const std::string& name);  // "ipopt"

/// settings checked by Optimise. Ipopt's own code runs one run at a time in the process
/// (MUMPS's sequential build is not thread-safe); the evaluations of concurrent runs overlap.
OptimiseResult OptimiseIpopt(const Problem& problem, const OptimiserSettings& settings,
                             const OptimiseHooks& hooks);

}  // namespace kurmet::tuner
