// Evaluates a batch on a pool of threads (OpenMPI workers come later): each evaluation's
// result goes to its own slot, so a batch's results do not depend on how many workers there
// are or in which order they finish.
#pragma once

#include <functional>

namespace kurmet::tuner {

/// 0: every core (std::thread::hardware_concurrency, at least 1).
int ResolveWorkers(int workers);

/// Runs evaluate(i) for every i in [0, count) on `workers` threads (the calling thread is
/// one of them). The first exception one of them throws is rethrown once all have stopped;
/// the others then take no new index.
void ParallelFor(int count, int workers, const std::function<void(int index)>& evaluate);

}  // namespace kurmet::tuner
