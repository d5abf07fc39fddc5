// Minimal fork-join parallelism. Work is split into tasks whose results go to fixed slots, so
// outputs never depend on the number of threads or on scheduling.
#pragma once

#include <functional>

namespace qscope {

// Threads to use for `requested` (0 = all hardware threads, at least 1).
int ResolveThreadCount(int requested);

// Calls task(i) for i in [0, num_tasks) on up to `num_threads` threads (0 = all), the
// calling thread included; tasks are handed out in order. Rethrows the first exception.
void ParallelFor(int num_tasks, int num_threads, const std::function<void(int)>& task);

}  // namespace qscope
